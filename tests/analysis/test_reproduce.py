"""tramdyn.analysis.reproduce: run list, summary builder, skip-if-unchanged, the CLI command."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from tramdyn.analysis import ensemble
from tramdyn.analysis import reproduce as rp
from tramdyn.errors import InputError

#: the numbers of runs on irregular track: ensembles (mean, median, interval, per seed)
ENSEMBLE_KEYS = (
    "tangent.energy_solid_J",
    "tangent.energy_irw_J",
    "tangent.energy_ratio",
    "edcs.off_time_s",
    "edcs.curve_exit_time_s",
    "edcs.on_time_s",
    "edcs.energy_edcs_J",
    "edcs.energy_solid_J",
    "edcs.energy_irw_J",
    "braking.off_time_s",
    "braking.on_time_s",
)
CONTRACT_KEYS = (
    *ENSEMBLE_KEYS,
    "steady.radius_m",
    "steady.front_outer_lateral_force_solid_N",
    "steady.front_outer_lateral_force_irw_N",
    "steady.frictional_power_solid_W",
    "steady.frictional_power_irw_W",
    "steady.force_crossover_radius_m",
    "steady.power_crossover_radius_m",
)
WHEELS = ["B1A1L", "B1A1R", "B1A2L", "B1A2R", "B2A1L", "B2A1R", "B2A2L", "B2A2R"]


def synthetic(
    energy=(1.0, 2.0, 3.0, 4.0, 100.0, 100.0, 100.0, 100.0),
    events=(),
    curve=(2.0, 6.0),
    direction="left",
    lateral=None,
    power=None,
    duration=10.0,
):
    """A small dataset with the variables the summary reads: 2 bogies, 8 wheels, 100 Hz."""
    t = np.arange(0.0, duration + 1e-9, 0.01)
    curvature = np.zeros((t.size, 4))
    for k, shift in enumerate((0.0, 0.2, 1.0, 1.2)):  # B1A1, B1A2, B2A1, B2A2
        curvature[(t >= curve[0] + shift) & (t <= curve[1] + shift), k] = 0.01
    lateral = np.zeros((t.size, 8)) if lateral is None else lateral
    power = np.zeros((t.size, 8)) if power is None else power
    config = {"track": {"curve": {"direction": direction}}}
    return xr.Dataset(
        {
            "frictional_energy": ("wheel", np.asarray(energy, float)),
            "lateral_force": (("time", "wheel"), lateral),
            "frictional_power": (("time", "wheel"), power),
            "axle_curvature": (("time", "axle"), curvature),
            "edcs_event_time": ("event", np.array([e[0] for e in events], float)),
            "edcs_event_bogie": ("event", np.array([e[1] for e in events], dtype="<U2")),
            "edcs_event_kind": ("event", np.array([e[2] for e in events], dtype="<U3")),
        },
        coords={
            "time": t,
            "wheel": WHEELS,
            "axle": ["B1A1", "B1A2", "B2A1", "B2A2"],
            "bogie": ["B1", "B2"],
        },
        attrs={"status": "ok", "config": json.dumps(config), "vehicle": "x", "load": "tare"},
    )


def test_figure_names_order_all_and_errors():
    assert rp.figure_names(None) == list(rp.FIGURES)
    assert rp.figure_names(["fig10", "fig4", "fig10"]) == ["fig4", "fig10"]
    assert rp.figure_names(["FIG2", "all"]) == list(rp.FIGURES)
    with pytest.raises(InputError, match="NAME"):
        rp.figure_names(["fig6"])  # a block diagram: nothing to run


def test_runs_for_shares_runs_between_figures_and_seeds_the_irregular_ones():
    names = [r.name for r in rp.runs_for(["fig2", "fig3", "fig11", "fig12"], seeds="2")]
    assert names == [
        "tangent-solid-seed1", "tangent-solid-seed2", "tangent-irw-seed1", "tangent-irw-seed2",
        "edcs-full-edcs-seed1", "edcs-full-edcs-seed2", "edcs-full-solid-seed1",
        "edcs-full-solid-seed2", "edcs-full-irw-seed1", "edcs-full-irw-seed2",
    ]
    # the default ensemble: seeds 1-10
    assert len(rp.runs_for(["fig2"])) == 2 * ensemble.DEFAULT_SEEDS
    steady = rp.runs_for(["fig5"], seeds="3")
    assert len(steady) == 2 * len(rp.STEADY_RADII)  # smooth track: one run per radius
    # every Fig. 5 run is at the sweep's lateral acceleration, on a curve that lasts the run
    for run in steady:
        scenario = rp.resolve(run)
        radius = scenario.track.curve.radius
        assert run.seed is None and scenario.track.irregularity.level == "none"
        assert scenario.speed**2 / radius == pytest.approx(rp.STEADY_ACCELERATION)
        assert scenario.track.curve.length > scenario.speed * scenario.duration
        assert scenario.track.curve.transition == 0.0


def test_the_ensembles_are_exactly_the_runs_on_irregular_track():
    irregular = {name for name, run in rp.RUNS.items() if rp.is_irregular(run)}
    assert irregular == {
        "tangent-solid", "tangent-irw", "edcs-tare", "edcs-full-edcs", "edcs-full-solid",
        "edcs-full-irw", "edcs-braking",
    }
    for name in irregular:
        members = rp.members(rp.RUNS[name], (3, 8))
        assert [m.seed for m in members] == [3, 8]
        assert [rp.resolve(m).track.irregularity.seed for m in members] == [3, 8]
    # switching the irregularity off makes a run single again
    assert rp.members(rp.RUNS["tangent-irw"], (3, 8), ["track.irregularity.level=none"]) == [
        rp.RUNS["tangent-irw"]
    ]


def test_steady_overrides_are_the_catalogues_and_hold_off_the_sweep_radii():
    """bench/steady_crossovers.py runs the Fig. 5 case at radii of its own: the same overrides
    as the catalogue's runs, and a radius off the sweep keeps the lateral acceleration and a
    curve that lasts the run."""
    from tramdyn.analysis.runs import steady_overrides

    for mode in rp.MODES:
        for radius in rp.STEADY_RADII:
            run = rp.RUNS[rp.steady_run_name(mode, radius)]
            assert run.overrides == steady_overrides(mode, radius)
    scenario = rp.resolve(rp.RunSpec("off-sweep", "curve", steady_overrides("irw", 60.0)))
    assert scenario.drive.mode == "irw" and scenario.track.curve.radius == 60.0
    assert scenario.speed**2 / 60.0 == pytest.approx(rp.STEADY_ACCELERATION)
    assert scenario.track.curve.length > scenario.speed * scenario.duration
    assert scenario.duration == rp.STEADY_DURATION


def test_fig5_sweep_reaches_500_m():
    assert rp.STEADY_RADII[0] == 25.0 and rp.STEADY_RADII[-1] == 500.0
    steps = np.diff([r for r in rp.STEADY_RADII if r >= 100.0])
    assert steps.max() <= 50.0  # the crossovers (paper: 200 and 350 m) are located to ~2 %


def test_every_run_resolves_and_hash_tracks_inputs():
    hashes = {rp.input_hash(rp.resolve(run)) for run in rp.RUNS.values()}
    assert len(hashes) == len(rp.RUNS)  # distinct inputs, distinct hashes
    run = rp.RUNS["curve-irw"]
    assert rp.input_hash(rp.resolve(run)) == rp.input_hash(rp.resolve(run))
    assert rp.input_hash(rp.resolve(run, ["duration=3"])) != rp.input_hash(rp.resolve(run))
    # the run cache keys on the irregularity seed
    members = rp.members(rp.RUNS["tangent-irw"], (1, 2, 3))
    assert len({rp.input_hash(rp.resolve(m)) for m in members}) == 3
    assert len({m.name for m in members}) == 3


def test_energy_events_and_curve_interval():
    data = synthetic(
        events=[(1.5, "B2", "off"), (8.0, "B1", "on"), (1.3, "B1", "off"), (9.0, "B1", "on")]
    )
    assert rp.bogie_energy(data) == pytest.approx(10.0)  # B1's four wheels only
    assert rp.bogie_energy(data, "B2") == pytest.approx(400.0)
    assert rp.switch_times(data) == (1.3, 8.0)
    off, on = rp.switch_times(data, "B2")
    assert off == 1.5 and math.isnan(on)
    entry, exit_ = rp.curve_interval(data, "B1A2")
    assert entry == pytest.approx(2.2) and exit_ == pytest.approx(6.2)
    # still on the curve at the end of the run: no exit time
    assert math.isnan(rp.curve_interval(synthetic(curve=(2.0, 20.0)), "B1A2")[1])


def test_steady_state_front_outer_wheel_and_window():
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    lateral = np.zeros((t.size, 8))
    lateral[:, 1] = np.where(t >= 8.0, 5000.0, 0.0)  # B1A1R
    lateral[:, 0] = np.where(t >= 8.0, -3000.0, 0.0)  # B1A1L
    power = np.zeros((t.size, 8))
    power[:, :4] = np.where(t >= 8.0, 10.0, 1.0)[:, None]
    power[:, 4:] = 1e6  # the second bogie is not counted
    left = synthetic(lateral=lateral, power=power)
    assert rp.front_outer_wheel(left) == "B1A1R"
    assert rp.steady_state(left) == pytest.approx((5000.0, 40.0))
    right = synthetic(lateral=lateral, power=power, direction="right")
    assert rp.steady_state(right)[0] == pytest.approx(-3000.0)


def test_crossover_radius():
    assert rp.crossover_radius([100, 200, 300], [3, 2, 0], [1, 1, 1]) == pytest.approx(250.0)
    assert rp.crossover_radius([100, 200], [3, 2], [1, 1]) is None  # beyond the sweep
    assert math.isnan(rp.crossover_radius([100, 200], [1, 0], [2, 2]))
    # a difference that touches zero on a sweep point crosses there
    assert rp.crossover_radius([100, 200, 300], [3, 1, 0], [1, 1, 1]) == pytest.approx(200.0)
    # two crossings: the crossover is the first, the others are listed
    radii, solid, irw = [25, 50, 75, 100], [5, -1, 2, -3], [0, 0, 0, 0]
    assert rp.crossover_radius(radii, solid, irw) == pytest.approx(25 + 25 * 5 / 6)
    changes = rp.sign_changes(radii, solid, irw)
    assert [way for _, way in changes] == ["down", "up", "down"]
    assert [at for at, _ in changes] == pytest.approx([25 + 25 * 5 / 6, 50 + 25 / 3, 85.0])
    summary_note = rp._crossover_note(radii, solid, irw, changes[0][0])
    assert summary_note.startswith("the first of the sign changes at 46 m (solid below IRW")


def test_crossover_on_a_smooth_synthetic_pair_within_the_grid_error():
    """Solid 1/R-like, IRW flat: the linear interpolation on the sweep's grid finds the exact
    zero (R = 350 m for the force-like pair, 200 m for the power-like) within 2 %."""
    radii = np.array(rp.STEADY_RADII)
    for exact in (200.0, 350.0):
        solid, irw = 5000.0 + 4000.0 * exact / radii, np.full(radii.size, 9000.0)
        assert rp.crossover_radius(radii, solid, irw) == pytest.approx(exact, rel=0.02)


def test_summary_values_ratios_and_checks_of_single_runs():
    # single runs (as with track.irregularity.level=none); synthetic energies: tangent
    # IRW/solid 1.5 (>= 1.2 passes), EDCS solid/EDCS 1.1 (< 1.15 fails), EDCS/IRW 1.0 (passes)
    def energy(total):
        return (total / 4,) * 4 + (0.0,) * 4

    datasets = {
        "tangent-solid": synthetic(energy=energy(4000.0)),
        "tangent-irw": synthetic(energy=energy(6000.0)),
        "edcs-full-edcs": synthetic(energy=energy(50e3)),
        "edcs-full-solid": synthetic(energy=energy(55e3)),
        "edcs-full-irw": synthetic(energy=energy(50e3)),
        "edcs-tare": synthetic(events=[(1.4, "B1", "off"), (8.0, "B1", "on")], curve=(1, 6.5)),
    }
    summary = rp.build_summary(datasets)
    assert set(CONTRACT_KEYS) <= set(summary)
    entry = summary["tangent.energy_solid_J"]
    assert entry["value"] == pytest.approx(4000.0)
    assert entry["paper"] == 3.7e3
    assert entry["ratio"] == pytest.approx(4000.0 / 3.7e3)
    assert summary["edcs.off_time_s"]["value"] == pytest.approx(1.4)
    assert summary["edcs.on_time_s"]["ratio"] == pytest.approx(8.0 / 8.3)
    assert summary["edcs.curve_exit_time_s"]["value"] == pytest.approx(6.7)
    assert summary["braking.on_time_s"]["value"] is None  # its run is missing
    verdicts = {c["name"].split(" >=")[0].split(" <=")[0]: c["passed"] for c in summary["checks"]}
    assert verdicts == {
        "tangent E_IRW / E_solid": True,
        "EDCS E_solid / E_EDCS": False,
        "EDCS E_EDCS / E_IRW": True,
    }
    json.dumps(summary, allow_nan=False)
    text = rp.summary_markdown(summary)
    assert "| frictional energy of bogie B1, tangent, solid axles |" in text
    assert "**FAIL**" in text
    assert summary["tangent.energy_ratio"]["value"] == pytest.approx(1.5)
    assert "per_seed" not in summary["tangent.energy_solid_J"]  # one run: no ensemble


def _energy(total):
    return (total / 4,) * 4 + (0.0,) * 4


def ensemble_datasets(seeds=(1, 2, 3)):
    """Synthetic ensembles of every run on irregular track, as :func:`rp.load_runs` gives."""
    solid, irw = [100.0, 200.0, 300.0], [150.0, 400.0, 350.0]  # means 200 and 300: ratio 1.5
    ensembles = {name: {} for name in ("tangent-solid", "tangent-irw", "edcs-tare",
                                       "edcs-full-edcs", "edcs-full-solid", "edcs-full-irw",
                                       "edcs-braking")}
    for k, seed in enumerate(seeds):
        e = ensembles
        e["tangent-solid"][seed] = synthetic(energy=_energy(solid[k]))
        e["tangent-irw"][seed] = synthetic(energy=_energy(irw[k]))
        e["edcs-full-edcs"][seed] = synthetic(energy=_energy(40e3 + 1e3 * k))
        e["edcs-full-solid"][seed] = synthetic(energy=_energy(55e3 + 1e3 * k))
        e["edcs-full-irw"][seed] = synthetic(energy=_energy(41e3))
        e["edcs-tare"][seed] = synthetic(
            events=[(1.3 + 0.1 * k, "B1", "off"), (8.0, "B1", "on")], curve=(1, 6.5)
        )
        # the last seed's braking run has no 'on' event
        events = [(1.4, "B1", "off")] + ([(7.9, "B1", "on")] if k < len(seeds) - 1 else [])
        e["edcs-braking"][seed] = synthetic(events=events)
    datasets = {name: members[seeds[0]] for name, members in ensembles.items()}
    return datasets, ensembles


def test_read_summary_variables_gives_what_xarray_reads(tmp_path):
    """The ensemble members' fast read: same variables, coordinates, strings and attributes."""
    from tramdyn.sim.results import write_dataset

    data = synthetic(events=[(1.5, "B2", "off"), (8.0, "B1", "on"), (1.3, "B1", "off")])
    data.attrs["input_hash"] = "abc"
    path = tmp_path / "run.nc"
    write_dataset(data, path)
    fast = rp.read_summary_variables(path)
    with xr.open_dataset(path, engine="h5netcdf") as whole:
        whole = whole.load()
    for name in rp.SUMMARY_VARIABLES:
        xr.testing.assert_identical(fast[name].reset_coords(drop=True),
                                    whole[name].reset_coords(drop=True))
    assert rp.switch_times(fast) == rp.switch_times(whole) == (1.3, 8.0)
    assert rp.bogie_energy(fast, "B2") == rp.bogie_energy(whole, "B2") == pytest.approx(400.0)
    assert rp.curve_interval(fast, "B1A2") == rp.curve_interval(whole, "B1A2")
    assert fast.attrs == whole.attrs
    assert "lateral_force" not in fast


def test_summary_of_ensembles_means_intervals_and_per_seed_values():
    seeds = (1, 2, 3)
    datasets, ensembles = ensemble_datasets(seeds)
    summary = rp.build_summary(datasets, ensembles, seeds)
    assert set(CONTRACT_KEYS) <= set(summary)
    for key in ENSEMBLE_KEYS:
        entry = summary[key]
        assert {"value", "median", "ci90", "per_seed", "seeds", "bootstrap"} <= set(entry)
        if key != "braking.on_time_s":
            assert entry["seeds"] == list(seeds) and len(entry["per_seed"]) == len(seeds)
    solid = summary["tangent.energy_solid_J"]
    assert solid["value"] == pytest.approx(200.0) and solid["median"] == pytest.approx(200.0)
    assert solid["per_seed"] == pytest.approx([100.0, 200.0, 300.0])
    assert solid["ci90"] == pytest.approx(list(ensemble.mean_interval([100.0, 200.0, 300.0])))
    assert solid["ratio"] == pytest.approx(200.0 / 3.7e3)
    ratio = summary["tangent.energy_ratio"]
    assert ratio["value"] == pytest.approx(1.5)  # the ratio of the means
    assert ratio["per_seed"] == pytest.approx([1.5, 2.0, 350.0 / 300.0])
    assert ratio["median"] == pytest.approx(1.5)
    assert ratio["ci90"] == pytest.approx(
        list(ensemble.ratio_interval([150.0, 400.0, 350.0], [100.0, 200.0, 300.0]))
    )
    assert ratio["paper"] == pytest.approx(5.7 / 3.7)
    assert summary["edcs.off_time_s"]["value"] == pytest.approx(1.4)  # 1.3, 1.4, 1.5
    assert summary["edcs.curve_exit_time_s"]["per_seed"] == pytest.approx([6.7] * 3)
    braking_on = summary["braking.on_time_s"]
    assert braking_on["seeds"] == [1, 2] and braking_on["missing_seeds"] == [3]
    # the checks judge the ensembles: ratio of the means with its interval
    tangent_check = summary["checks"][0]
    assert tangent_check["name"].startswith("tangent E_IRW / E_solid")
    assert tangent_check["value"] == pytest.approx(1.5) and tangent_check["passed"] is True
    assert tangent_check["ci90"] == pytest.approx(ratio["ci90"])
    assert tangent_check["seeds"] == list(seeds)
    assert tangent_check["interval_clear"] is (ratio["ci90"][0] >= 1.2)
    assert summary["meta"]["ensemble"]["seeds"] == list(seeds)
    assert summary["meta"]["ensemble"]["figure_seed"] == 1
    assert "tangent-irw-seed3" in summary["meta"]["runs"]
    json.dumps(summary, allow_nan=False)
    text = rp.summary_markdown(summary)
    header = "| quantity | key | ours | median | 90 % interval | seeds | paper | ours / paper |"
    assert header in text
    assert "| `tangent.energy_ratio` | 1.500 | 2.000 | 1.167 |" in text  # seed by seed
    assert "| 2 (none on 3) |" in text  # the braking run without an 'on' event
    assert "seed 1, like the paper's" in text


def test_a_failed_member_is_left_out_of_its_ensemble():
    datasets, ensembles = ensemble_datasets()
    ensembles["tangent-irw"][2].attrs["status"] = "failed: test"
    summary = rp.build_summary(datasets, ensembles, (1, 2, 3, 4))
    irw = summary["tangent.energy_irw_J"]
    assert irw["seeds"] == [1, 3] and irw["missing_seeds"] == [2, 4]
    assert irw["value"] == pytest.approx(250.0)
    assert summary["tangent.energy_ratio"]["seeds"] == [1, 3]  # the pairs both seeds have
    assert "tangent-irw-seed2 (failed: test)" in rp.summary_markdown(summary)


def test_summary_of_the_radius_sweep():
    datasets = {}
    for k, radius in enumerate(rp.STEADY_RADII):
        for mode, force in (("solid", 20e3 - 50.0 * radius), ("irw", 10e3)):
            t = np.arange(0.0, 8.0 + 1e-9, 0.01)
            lateral = np.zeros((t.size, 8))
            lateral[:, 1] = force
            power = np.zeros((t.size, 8))
            power[:, 0] = 1000.0 / (k + 1) if mode == "solid" else 300.0
            datasets[rp.steady_run_name(mode, radius)] = synthetic(
                lateral=lateral, power=power, duration=8.0
            )
    summary = rp.build_summary(datasets)
    assert summary["steady.radius_m"]["value"] == list(rp.STEADY_RADII)
    assert summary["steady.front_outer_lateral_force_irw_N"]["value"] == pytest.approx(
        [10e3] * len(rp.STEADY_RADII)
    )
    # solid force 20 kN - 50 N/m R equals the IRW 10 kN at R = 200 m (a sweep point)
    assert summary["steady.force_crossover_radius_m"]["value"] == pytest.approx(200.0)
    # solid power 1000/(k+1) W meets the IRW 300 W between 75 m (333 W) and 100 m (250 W)
    assert summary["steady.power_crossover_radius_m"]["value"] == pytest.approx(
        75.0 + 25.0 * (1000 / 3 - 300) / (1000 / 3 - 250)
    )
    assert "note" not in summary["steady.force_crossover_radius_m"]
    fig5_check = summary["checks"][-1]
    assert fig5_check["name"].startswith("Fig. 5") and fig5_check["passed"] is False
    # no crossover in the sweep: null, with the reason
    for radius in rp.STEADY_RADII:
        datasets[rp.steady_run_name("solid", radius)]["lateral_force"][:] = 5e3
        data = datasets[rp.steady_run_name("irw", radius)]
        data["lateral_force"][:] = 0.0
        data["frictional_power"][:] = 0.0
    summary = rp.build_summary(datasets)
    for key in ("steady.force_crossover_radius_m", "steady.power_crossover_radius_m"):
        assert summary[key]["value"] is None
        assert summary[key]["note"].startswith("> 500 m (solid exceeds IRW at every radius")
    assert "> 500 m (solid exceeds IRW" in rp.summary_markdown(summary)


@pytest.mark.slow
def test_reproduce_fig4_small_then_skips_unchanged(tmp_path):
    """`reproduce fig4` with the one-bogie module-a for 0.3 s: files, then skip-if-unchanged."""
    small = ["vehicle.name=module-a", "duration=0.3"]
    first = rp.reproduce(["fig4"], tmp_path, jobs=1, extra_overrides=small)
    assert [(r.name, r.skipped, r.status) for r in first.runs] == [
        ("curve-solid", False, "ok"),
        ("curve-irw", False, "ok"),
    ]
    run_file = tmp_path / "runs" / "curve-solid.nc"
    with xr.open_dataset(run_file, engine="h5netcdf") as data:
        assert data.attrs["input_hash"] == rp.input_hash(rp.resolve(rp.RUNS["curve-solid"], small))
        assert json.loads(data.attrs["config"])["vehicle"]["name"] == "module-a"
    assert (tmp_path / "fig4.png").stat().st_size > 10_000
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(CONTRACT_KEYS) <= set(summary)
    assert summary["meta"]["runs"]["curve-solid"]["vehicle"] == "module-a"
    stamp = run_file.stat().st_mtime_ns

    again = rp.reproduce(["fig4"], tmp_path, jobs=1, extra_overrides=small, figures=False)
    assert all(r.skipped for r in again.runs)
    assert run_file.stat().st_mtime_ns == stamp

    changed = rp.reproduce(
        ["fig4"], tmp_path, jobs=1, extra_overrides=[*small[:1], "duration=0.35"], figures=False
    )
    assert [r.skipped for r in changed.runs] == [False, False]
    assert run_file.stat().st_mtime_ns != stamp


@pytest.mark.slow
def test_reproduce_fig2_ensemble_small(tmp_path):
    """`reproduce fig2 --seeds 2` with module-a for 0.3 s: one run file per seed and mode, the
    summary over both seeds, the figure from seed 1; adding seed 3 runs only seed 3."""
    small = ["vehicle.name=module-a", "duration=0.3"]
    first = rp.reproduce(["fig2"], tmp_path, jobs=1, extra_overrides=small, seeds="2")
    assert [(r.name, r.skipped, r.status) for r in first.runs] == [
        ("tangent-solid-seed1", False, "ok"),
        ("tangent-solid-seed2", False, "ok"),
        ("tangent-irw-seed1", False, "ok"),
        ("tangent-irw-seed2", False, "ok"),
    ]
    summary = json.loads((tmp_path / "summary.json").read_text())
    for key in ("tangent.energy_solid_J", "tangent.energy_irw_J", "tangent.energy_ratio"):
        assert summary[key]["seeds"] == [1, 2] and len(summary[key]["per_seed"]) == 2
    # the summary read seed 2 from its reduced load: the same number as from the whole file
    with xr.open_dataset(tmp_path / "runs" / "tangent-irw-seed2.nc", engine="h5netcdf") as data:
        assert summary["tangent.energy_irw_J"]["per_seed"][1] == pytest.approx(
            rp.bogie_energy(data.load())
        )
        assert json.loads(data.attrs["config"])["track"]["irregularity"]["seed"] == 2
    energies = summary["tangent.energy_irw_J"]["per_seed"]
    assert energies[0] != energies[1]  # two samples of the track, two results
    assert (tmp_path / "fig2.png").stat().st_size > 10_000
    datasets, ensembles = rp.load_runs(tmp_path / "runs", (1, 2), small)
    assert set(ensembles["tangent-irw"]) == {1, 2}
    assert "lateral_force" in datasets["tangent-irw"]  # the figure's seed, whole
    assert "lateral_force" not in ensembles["tangent-irw"][2]
    from tramdyn.analysis.figures import sample_text

    assert sample_text(datasets["tangent-irw"]).startswith("one sample: irregularity seed 1")

    more = rp.reproduce(["fig2"], tmp_path, jobs=1, extra_overrides=small, seeds="1-3",
                        figures=False)
    assert [r.name for r in more.runs if not r.skipped] == [
        "tangent-solid-seed3", "tangent-irw-seed3"
    ]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["tangent.energy_ratio"]["seeds"] == [1, 2, 3]


def test_cli_rejects_bad_seeds(capsys):
    from tramdyn.cli import main

    assert main(["reproduce", "fig2", "--seeds", "5-2", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --seeds = '5-2': must be N (seeds 1..N), A-B")
    assert err.count("\n") == 1


def test_cli_rejects_unknown_figure(capsys):
    from tramdyn.cli import main
    from tramdyn.cli import reproduce as _reproduce  # noqa: F401  (registers the command)

    assert main(["reproduce", "fig7", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "fig7" in err and "fig13" in err and "\n" == err[-1]
    assert err.count("\n") == 1


def test_input_hash_follows_the_engine_source(monkeypatch):
    """A changed model source (kernel, contact law, profile) must re-run the cases: the hash
    carries tramdyn.engine_digest (before, only the version: an edited contact law reused the
    stale runs)."""
    import tramdyn

    run = rp.resolve(rp.RUNS["curve-solid"])
    before = rp.input_hash(run)
    rp._engine_digest.cache_clear()
    monkeypatch.setattr(tramdyn, "engine_digest", lambda: "an edited engine")
    try:
        assert rp.input_hash(run) != before
    finally:
        rp._engine_digest.cache_clear()


def test_prepare_workers_compiles_once_and_builds_each_vehicle_once(monkeypatch):
    """Before the parallel runs: a cold numba cache gets one short run (it compiles every
    kernel), every other vehicle only its contact tables; a filled cache no run at all."""
    import tramdyn
    from tramdyn.scenarios import build

    calls = []

    class Built:
        def __init__(self, scenario):
            self.scenario = scenario

        def run(self):
            calls.append(("run", self.scenario.vehicle.model_dump_json(), self.scenario.duration))

    def fake_build(scenario):
        calls.append(("build", scenario.vehicle.model_dump_json(), scenario.duration))
        return Built(scenario)

    monkeypatch.setattr(build, "build_simulation", fake_build)
    runs = [rp.RUNS[name] for name in ("edcs-tare", "edcs-full-edcs", "edcs-full-solid")]
    tare, full = (rp.resolve(run).vehicle.model_dump_json() for run in runs[:2])
    assert tare != full
    duration = rp.resolve(runs[1]).duration
    short = rp.WARM_UP_DURATION

    monkeypatch.setattr(tramdyn, "numba_cache_is_cold", lambda: True)
    rp.prepare_workers(runs)
    assert calls == [("build", tare, short), ("run", tare, short), ("build", full, duration)]

    calls.clear()
    monkeypatch.setattr(tramdyn, "numba_cache_is_cold", lambda: False)
    rp.prepare_workers(runs)
    assert calls == [("build", tare, rp.resolve(runs[0]).duration), ("build", full, duration)]
