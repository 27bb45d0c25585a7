"""The ``tramdyn`` command. Thin: parse, call the Python API, print.

Each sub-module registers its commands on :data:`tramdyn.cli._app.app`. Errors that are the
user's (bad input) and errors of a computation print one line on stderr and exit non-zero;
``tramdyn --debug ...`` shows the traceback instead.
"""

from __future__ import annotations

import signal
import sys

import typer

try:  # typer >= 0.2x vendors its own click; older ones use the click package
    from typer._click import exceptions as click_exceptions
except ImportError:  # pragma: no cover
    from click import exceptions as click_exceptions

# Command modules: importing them registers their commands.
from tramdyn.cli import contact as _contact  # noqa: E402,F401
from tramdyn.cli import docs as _docs  # noqa: E402,F401
from tramdyn.cli import geometry as _geometry  # noqa: E402,F401
from tramdyn.cli import report as _report  # noqa: E402,F401
from tramdyn.cli import reproduce as _reproduce  # noqa: E402,F401
from tramdyn.cli import run as _run  # noqa: E402,F401
from tramdyn.cli import sweep as _sweep  # noqa: E402,F401
from tramdyn.cli import track as _track  # noqa: E402,F401
from tramdyn.cli._app import STATE, app
from tramdyn.errors import TramdynError

EXIT_INPUT = 2
EXIT_FAILED = 1


def _terminate(signum, frame):  # noqa: ARG001
    # SIGTERM like Ctrl-C: a run stops between two chunks, keeps what it computed (marked
    # failed) and every file is written whole or not at all
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    args = sys.argv[1:] if argv is None else list(argv)
    if argv is None:  # the console script, not a call from Python (tests, notebooks)
        signal.signal(signal.SIGTERM, _terminate)
    debug = "--debug" in args
    try:
        result = app(args=args, standalone_mode=False, prog_name="tramdyn")
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        print("error: interrupted", file=sys.stderr)
        return 130
    except click_exceptions.NoArgsIsHelpError as exc:
        print(exc.format_message(), file=sys.stderr)
        return 0
    except click_exceptions.ClickException as exc:
        if debug:
            raise
        message = " ".join(exc.format_message().split())
        print(f"error: {message}", file=sys.stderr)
        return EXIT_INPUT
    except TramdynError as exc:
        if debug or STATE["debug"]:
            raise
        code = EXIT_INPUT if isinstance(exc, ValueError) else EXIT_FAILED
        print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
        return code
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug, not the user's input: still one line unless --debug
        if debug or STATE["debug"]:
            raise
        text = " ".join(str(exc).split())
        print(
            f"error: internal error ({type(exc).__name__}: {text}); "
            "rerun with --debug for the traceback",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return int(result or 0) if isinstance(result, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
