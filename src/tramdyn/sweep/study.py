"""Study files: a base scenario, overrides as a grid and/or a list of cases, seeds and metrics.

The YAML form (the contract of issue 9)::

    base: edcs                      # preset name or scenario file
    set: {vehicle.name: module-a, duration: 8}
    grid:                           # every combination (product) of these values
      track.curve.radius: [50, 100]
      vehicle.load: [tare, full]
    linked:                         # optional: more grid axes, each a list of override
      operating_point:              # mappings whose keys change together
        - {track.curve.radius: 25, speed: 3.536}
        - {track.curve.radius: 200, speed: 10.0}
    cases:                          # optional extra cases, each a dict of overrides
      - {speed: 5.0}
    seeds: [1, 2]                   # optional: track.irregularity.seed, crossed with every case
    metrics: [frictional_energy, edcs_off_delay, edcs_on_delay, edcs_switch_count]

A case is the dict of its resolved overrides (``set``, then the grid point or extra case, then
the seed). A grid point takes one value of every ``grid`` key and one mapping of every
``linked`` axis (the axes in file order, ``grid`` before ``linked``); a key may belong to one
axis only. Its id is a hash of ``base`` and those overrides, so it does not depend on the order
of the cases in the file; the study fingerprint hashes the whole definition.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tramdyn.errors import InputError
from tramdyn.params.reading import safe_load
from tramdyn.sweep.cases import Case, _hash, case_hash  # noqa: F401  (case_hash: the study's API)

STUDY_KEYS = (
    "base", "set", "grid", "linked", "cases", "seeds", "metrics", "name", "description",
    "conclusions",
)
#: what ``conclusions`` allows: ``paper``, the paper's conclusions C1-C4
#: (:mod:`tramdyn.sweep.conclusions`)
CONCLUSION_SETS = ("paper",)
SEED_KEY = "track.irregularity.seed"
PRESET_DIR = Path(__file__).resolve().parent / "presets"


@dataclass
class Study:
    """A validated study definition."""

    base: str
    set: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, list[Any]] = field(default_factory=dict)
    #: axis name -> list of override mappings (the keys of one mapping change together)
    linked: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    cases: list[dict[str, Any]] = field(default_factory=list)
    seeds: list[int] = field(default_factory=list)
    metrics: list[str] = field(default_factory=list)
    name: str = "study"
    description: str = ""
    #: None, or a set of conclusions (:data:`CONCLUSION_SETS`): every point of the grid, the
    #: linked axes and the cases is then expanded into the reproduction's runs that decide them
    #: (``seeds`` are those runs' irregularity ensemble), see :mod:`tramdyn.sweep.conclusions`
    conclusions: str | None = None

    def definition(self) -> dict[str, Any]:
        """The parts that decide what is computed (name and description left out)."""
        definition = {
            "base": self.base,
            "set": self.set,
            "grid": self.grid,
            "cases": self.cases,
            "seeds": self.seeds,
            "metrics": self.metrics,
        }
        if self.linked:  # only when used: the fingerprints of older studies stay the same
            definition["linked"] = self.linked
        if self.conclusions:
            definition["conclusions"] = self.conclusions
        return definition

    def fingerprint(self) -> str:
        """Hash of the definition; a changed study has a different fingerprint."""
        return _hash(self.definition())

    def points(self) -> list[dict[str, Any]]:
        """The factor points: the grid and linked product, then the extra cases (overrides
        without ``set`` and seeds)."""
        points: list[dict[str, Any]] = []
        # every axis as a list of override mappings: a grid key's values become {key: value}
        axes = [[{key: value} for value in values] for key, values in self.grid.items()]
        axes += [list(mappings) for mappings in self.linked.values()]
        if axes:
            for combination in itertools.product(*axes):
                point: dict[str, Any] = {}
                for overrides in combination:
                    point.update(overrides)
                points.append(point)
        points.extend(dict(c) for c in self.cases)
        return points or [{}]

    def expand(self) -> list[Case]:
        """Every case: the grid product, then the extra cases, each crossed with the seeds (a
        conclusions study: each point crossed with the runs of its conclusions)."""
        if self.conclusions:
            from tramdyn.sweep.conclusions import expand_conclusions

            return expand_conclusions(self)
        points = self.points()
        cases: list[Case] = []
        seen: set[str] = set()
        for point in points:
            for seed in self.seeds or [None]:
                overrides = dict(self.set)
                overrides.update(point)
                if seed is not None:
                    overrides[SEED_KEY] = seed
                case_id = case_hash(self.base, overrides)
                if case_id not in seen:  # a grid point repeated as an extra case runs once
                    seen.add(case_id)
                    cases.append(Case(case_id, overrides))
        return cases


def study_preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


def load_study(spec: str | Path) -> Study:
    """Read and check a study: a preset name (``sensitivity-entrance``, ...) or a YAML file.

    A relative scenario file named by ``base`` is looked up next to the study file first.
    """
    from tramdyn.sweep.metrics import METRICS

    text_spec = str(spec)
    path = Path(text_spec)
    if text_spec in study_preset_names():
        path = PRESET_DIR / f"{text_spec}.yaml"
    if not path.is_file():
        raise InputError(
            "study", text_spec, f"a study YAML file or a preset ({', '.join(study_preset_names())})"
        )
    try:
        data = safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        first = " ".join(str(exc).split())[:120]
        raise InputError("study file", str(path), f"readable YAML ({first})") from None
    if not isinstance(data, dict):
        raise InputError("study file", str(path), "a YAML mapping with base, set, grid, ...")
    unknown = sorted(set(data) - set(STUDY_KEYS))
    if unknown:
        raise InputError("study key", unknown[0], f"one of {', '.join(STUDY_KEYS)}")
    base = data.get("base")
    if not isinstance(base, str) or not base:
        raise InputError("study base", base, "a scenario preset name or scenario file")
    candidate = path.parent / base
    if Path(base).suffix and not Path(base).is_absolute() and candidate.is_file():
        base = str(candidate.resolve())
    set_ = _mapping(data, "set")
    grid = _mapping(data, "grid")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise InputError(f"study grid.{key}", values, "a non-empty list of values")
    linked = _mapping(data, "linked")
    axis_of = {str(key): "grid" for key in grid}  # which axis sets each key
    for name, mappings in linked.items():
        if (
            not isinstance(mappings, list)
            or not mappings
            or not all(isinstance(m, dict) and m for m in mappings)
        ):
            raise InputError(
                f"study linked.{name}", mappings, "a non-empty list of mappings of overrides"
            )
        keys = sorted({str(k) for m in mappings for k in m})
        for key in keys:
            # the same key, or a key and one of its parts (track.curve, track.curve.radius), in
            # two axes would make the case depend on the order of the axes
            clash = next((k for k in axis_of if _overlaps(k, key)), None)
            if clash is not None:
                raise InputError(
                    f"study linked.{name}", key,
                    f"keys set by no other axis ({clash} is set by {axis_of[clash]})",
                )
        axis_of.update(dict.fromkeys(keys, f"linked.{name}"))
    cases = data.get("cases") or []
    if not isinstance(cases, list) or not all(isinstance(c, dict) for c in cases):
        raise InputError("study cases", cases, "a list of mappings of dotted keys to values")
    seeds = data.get("seeds") or []
    if not isinstance(seeds, list) or not all(
        isinstance(s, int) and not isinstance(s, bool) for s in seeds
    ):
        raise InputError("study seeds", seeds, "a list of integers")
    conclusions = data.get("conclusions")
    if conclusions is not None and conclusions not in CONCLUSION_SETS:
        raise InputError("study conclusions", conclusions, f"one of {', '.join(CONCLUSION_SETS)}")
    metrics = data.get("metrics") or []
    if conclusions is not None:
        from tramdyn.sweep.conclusions import CONCLUSION_METRICS

        if metrics:
            raise InputError(
                "study metrics", metrics, "absent in a conclusions study (they are implied)"
            )
        metrics = list(CONCLUSION_METRICS)
    if not isinstance(metrics, list):
        raise InputError("study metrics", metrics, "a list of metric names")
    for metric in metrics:
        if metric not in METRICS:
            raise InputError("study metric", metric, f"one of {', '.join(sorted(METRICS))}")
    return Study(
        base=base,
        set={str(k): v for k, v in set_.items()},
        grid={str(k): list(v) for k, v in grid.items()},
        linked={
            str(name): [{str(k): v for k, v in m.items()} for m in mappings]
            for name, mappings in linked.items()
        },
        cases=[{str(k): v for k, v in c.items()} for c in cases],
        seeds=list(seeds),
        metrics=list(metrics),
        name=str(data.get("name") or path.stem),
        description=str(data.get("description") or ""),
        conclusions=conclusions,
    )


def _overlaps(first: str, second: str) -> bool:
    """True when two dotted keys name the same setting or one contains the other."""
    return first == second or first.startswith(second + ".") or second.startswith(first + ".")


def _mapping(data: dict, key: str) -> dict:
    value = data.get(key) or {}
    if not isinstance(value, dict):
        raise InputError(f"study {key}", value, "a mapping of dotted scenario keys to values")
    return value
