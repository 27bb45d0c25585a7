"""Bad input through the CLI: non-zero exit, one line naming the field, no traceback, no output
file created or damaged. The table in docs/reliability.md is written from these cases:

    python tests/test_bad_input.py        # rewrites docs/reliability.md
"""

from __future__ import annotations

import contextlib
import io
import math
from pathlib import Path

import pytest

from tramdyn.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "reliability.md"

# (what is wrong, command line, a word the message must contain). {dir} is a scratch folder
# holding the files made by make_files(); {out} an output path there that must stay untouched.
CASES: list[tuple[str, list[str], str]] = [
    ("unknown command", ["fly"], "No such command"),
    ("unknown option", ["run", "curve", "--speed", "3"], "--speed"),
    ("unknown scenario preset", ["run", "curv"], "scenario"),
    ("missing scenario file", ["run", "{dir}/none.yaml"], "scenario file"),
    ("empty scenario file", ["run", "{dir}/empty.yaml"], "scenario file"),
    ("binary garbage as scenario", ["run", "{dir}/garbage.yaml"], "scenario file"),
    ("scenario not a mapping", ["run", "{dir}/list.yaml"], "mapping"),
    ("unknown scenario key in a file", ["run", "{dir}/unknown_key.yaml"], "wheels"),
    ("missing required key", ["run", "{dir}/no_speed.yaml"], "speed"),
    ("--set without '='", ["run", "curve", "--set", "duration"], "--set"),
    ("--set unknown key (closest given)", ["run", "curve", "--set", "track.curve.radiuss=5"],
     "track.curve.radius"),
    ("--set wrong type", ["run", "curve", "--set", "speed=fast"], "speed"),
    ("negative radius", ["run", "curve", "--set", "track.curve.radius=-5"], "radius"),
    ("negative duration", ["run", "curve", "--set", "duration=-1"], "duration"),
    ("speed out of range", ["run", "curve", "--set", "speed=400"], "speed"),
    ("unknown drive mode", ["run", "curve", "--set", "drive.mode=warp"], "drive.mode"),
    ("unknown load case", ["run", "curve", "--set", "vehicle.load=crush"], "vehicle.load"),
    ("unknown integrator", ["run", "curve", "--set", "solver.method=euler"], "solver.method"),
    ("Jacobian interval zero", ["run", "curve", "--set", "solver.jacobian_interval=0"],
     "solver.jacobian_interval"),
    ("vehicle layout with two B in a row", ["run", "curve", "--set", "vehicle.layout=ABBA"],
     "vehicle.layout"),
    ("unknown vehicle", ["run", "curve", "--set", "vehicle.name=tram99"], "tram99"),
    ("cant without transition (contradictory)",
     ["run", "curve", "--set", "track.curve.cant=0.1"], "transition"),
    ("unknown irregularity level", ["run", "tangent", "--set",
     "track.irregularity.level=extreme"], "irregularity"),
    ("negative EDCS threshold", ["run", "edcs", "--set", "drive.edcs.torque_threshold=-5"],
     "torque_threshold"),
    ("misspelt EDCS key", ["run", "edcs", "--set", "drive.edcs.hold_tim=1"], "hold_time"),
    ("drive torque limit zero", ["run", "edcs", "--set",
     "drive.overrides.motor.torque_limit=0"], "torque_limit"),
    ("output with a wrong suffix", ["run", "curve", "--out", "{dir}/run.txt"], "--out"),
    ("existing output without --overwrite", ["run", "curve", "--out", "{out}"], "--overwrite"),
    ("unknown wheel profile", ["contact-geometry", "--wheel", "s1001", "--rail", "uic60"],
     "wheel"),
    ("rail where a wheel is expected", ["contact-geometry", "--wheel", "uic60", "--rail",
     "uic60"], "wheel"),
    ("missing profile file", ["contact-geometry", "--wheel", "{dir}/none.prw", "--rail",
     "uic60"], "file"),
    ("binary garbage profile", ["contact-geometry", "--wheel", "{dir}/garbage.prw", "--rail",
     "uic60"], "profile"),
    ("non-monotonic profile points", ["contact-geometry", "--wheel", "{dir}/undercut.csv",
     "--rail", "uic60"], "monotonic"),
    ("profile in the wrong units", ["contact-geometry", "--wheel", "{dir}/metres_as_mm.csv",
     "--rail", "uic60"], "extent"),
    ("gauge too small for the flanges", ["contact-geometry", "--wheel", "s1002", "--rail",
     "uic60", "--gauge", "1.372"], "gauge"),
    ("negative wheel load", ["contact-case", "--wheel", "s1002", "--rail", "uic60", "--y", "0",
     "--yaw", "0", "--wheel-load", "-1", "--speed", "2"], "wheel load"),
    ("friction zero", ["contact-case", "--wheel", "s1002", "--rail", "uic60", "--y", "0",
     "--yaw", "0", "--wheel-load", "1e4", "--speed", "2", "--mu", "0"], "mu"),
    ("impossible Poisson ratio", ["contact-case", "--wheel", "s1002", "--rail", "uic60", "--y",
     "0", "--yaw", "0", "--wheel-load", "1e4", "--speed", "2", "--poisson", "0.7"], "poisson"),
    ("y outside the table", ["contact-case", "--wheel", "s1002", "--rail", "uic60", "--y",
     "0.2", "--yaw", "0", "--wheel-load", "1e4", "--speed", "2"], "y"),
    ("route segment of negative length", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.route=[{{tangent: -20}}]", "--out", "{dir}/route.nc"], "track.route[0].tangent"),
    ("route curve radius below 10 m", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.route=[{{tangent: 20}}, {{curve: {{radius: 8, length: 10}}}}]", "--out",
     "{dir}/route.nc"], "track.route[1].curve.radius"),
    ("route CSV with s not increasing", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.route={dir}/s_back.csv", "--out", "{dir}/route.nc"], "strictly increasing"),
    ("polyline with a kink", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.polyline={dir}/kink.csv", "--out", "{dir}/route.nc"], "kink"),
    ("polyline with a duplicated point", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.polyline={dir}/twice.csv", "--out", "{dir}/route.nc"], "duplicated point"),
    ("route curve of negative length", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.route=[{{tangent: 20}}, {{curve: {{radius: 50, length: -5}}}}]", "--out",
     "{dir}/route.nc"], "track.route[1].curve.length"),
    ("route CSV with a radius below 10 m", ["run", "curve", "--set", "track.curve=null", "--set",
     "track.route={dir}/tight.csv", "--out", "{dir}/route.nc"], "radius >= 10 m"),
    ("polyline sharper than 10 m after smoothing", ["run", "curve", "--set", "track.curve=null",
     "--set", "track.polyline={dir}/sharp.csv", "--out", "{dir}/route.nc"], "radius >= 10 m"),
    ("route and curve together", ["run", "curve", "--set", "track.route=[{{tangent: 50}}]"],
     "track.curve=null"),
    ("speed limit zero", ["run", "curve", "--set",
     "drive.speed_profile={{limits: [[0, 8.0], [50, 0]]}}", "--out", "{dir}/route.nc"],
     "drive.speed_profile.limits[1] speed"),
    ("speed limit negative", ["run", "curve", "--set",
     "drive.speed_profile={{limits: [[0, -3.0]]}}", "--out", "{dir}/route.nc"],
     "drive.speed_profile.limits[0] speed"),
    ("speed limits with s not increasing", ["run", "curve", "--set",
     "drive.speed_profile={{limits: [[0, 8.0], [50, 6.0], [40, 8.0]]}}", "--out",
     "{dir}/route.nc"], "drive.speed_profile.limits[2] s"),
    ("stops with s not increasing", ["run", "curve", "--set",
     "drive.speed_profile={{limits: [[0, 8.0]], stops: [[50, 10], [30, 10]]}}", "--out",
     "{dir}/route.nc"], "drive.speed_profile.stops[1] s"),
    ("speed profile with a torque program", ["run", "edcs-braking", "--set",
     "drive.speed_profile={{limits: [[0, 8.0]]}}"], "drive.speed_profile"),
    ("unknown ERRI level", ["irregularity", "--level", "extreme", "--length", "100"], "level"),
    ("negative irregularity length", ["irregularity", "--level", "high", "--length", "-5"],
     "length"),
]


def make_files(folder: Path) -> None:
    (folder / "empty.yaml").write_text("")
    (folder / "garbage.yaml").write_bytes(bytes(range(256)) * 8)
    (folder / "list.yaml").write_text("- 1\n- 2\n")
    (folder / "unknown_key.yaml").write_text("speed: 5\nduration: 1\nwheels: 3\n")
    (folder / "no_speed.yaml").write_text("duration: 1\n")
    (folder / "garbage.prw").write_bytes(bytes(range(256)) * 8)
    (folder / "undercut.csv").write_text(
        "# units: mm\n" + "".join(f"{y},{0.01 * y * y}\n" for y in [-60, -50, -55, -40] +
                                  list(range(-30, 60, 5)))
    )
    (folder / "metres_as_mm.csv").write_text(
        "# units: m\n" + "".join(f"{y},{-0.05 * y}\n" for y in range(-60, 60, 2))
    )
    (folder / "existing.nc").write_bytes(b"previous results")
    (folder / "s_back.csv").write_text("s [m],curvature [1/m],cant [m]\n0,0,0\n50,0.01,0\n"
                                       "40,0.01,0\n")
    (folder / "kink.csv").write_text("x,y\n" + "".join(f"{x},0\n" for x in range(20)) +
                                     "".join(f"19,{y}\n" for y in range(1, 20)))
    (folder / "tight.csv").write_text("s,curvature,cant\n0,0,0\n10,0.2,0\n30,0.2,0\n40,0,0\n")
    # a tangent, then points every 0.4 m on a 4 m radius: 5.7 deg between chords (no kink),
    # still 8.8 m of radius after the 10 m smoothing
    arc = [(19 + 4 * math.sin(0.1 * k), 4 * (1 - math.cos(0.1 * k))) for k in range(1, 30)]
    (folder / "sharp.csv").write_text("x,y\n" + "".join(f"{x},0\n" for x in range(20)) +
                                      "".join(f"{x:.4f},{y:.4f}\n" for x, y in arc))
    (folder / "twice.csv").write_text("x,y\n" + "".join(f"{x},0\n" for x in range(10)) +
                                      "".join(f"{x},0\n" for x in range(9, 30)))


def run_case(args: list[str], folder: Path) -> tuple[int, str]:
    resolved = [a.format(dir=folder, out=folder / "existing.nc") for a in args]
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(resolved)
    return code, err.getvalue()


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("bad")
    make_files(path)
    return path


def test_at_least_30_distinct_cases():
    assert len(CASES) >= 30
    assert len({tuple(args) for _, args, _ in CASES}) == len(CASES)


@pytest.mark.parametrize("what, args, needle", CASES, ids=[c[0] for c in CASES])
def test_bad_input(folder, what, args, needle):
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    code, err = run_case(args, folder)
    assert code != 0, what
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert needle in lines[0], lines[0]
    after = {p.name: p.read_bytes() for p in folder.iterdir()}
    assert after == before  # nothing created, nothing damaged


def table(folder: Path) -> str:
    rows = ["| input | command | message |", "|---|---|---|"]
    for what, args, _ in CASES:
        _, err = run_case(args, folder)
        message = err.strip().replace(str(folder), "DIR").replace("|", "\\|")
        command = " ".join(args).replace("{dir}", "DIR").replace("{out}", "DIR/existing.nc")
        command = command.replace("{{", "{").replace("}}", "}")
        rows.append(f"| {what} | `tramdyn {command}` | `{message}` |")
    return "\n".join(rows)


def test_docs_table_is_current(folder):
    if not DOC.is_file():
        pytest.skip("docs/reliability.md not present")
    text = DOC.read_text(encoding="utf-8")
    for what, _args, _ in CASES:
        assert f"| {what} |" in text, f"regenerate docs/reliability.md ({what})"


MARKER = "<!-- end of the generated table -->"

if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory() as scratch:
        path = Path(scratch)
        make_files(path)
        body = table(path)
    rest = DOC.read_text(encoding="utf-8").split(MARKER, 1)[1] if DOC.is_file() else "\n"
    DOC.write_text(
        "# Reliability: bad input, failing runs, data safety\n\n"
        "## Bad input\n\n"
        "Written by `python tests/test_bad_input.py` from the cases of that test module, which "
        "asserts for each: non-zero exit, one line naming the field, no traceback, no output "
        "file created or damaged.\n\n" + body + "\n\n" + MARKER + rest,
        encoding="utf-8",
    )
