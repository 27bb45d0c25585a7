"""Results of a run as an xarray Dataset (the results contract of DESIGN.md) and its file I/O.

xarray is imported where a dataset is made: importing it (with pandas) takes about 0.35 s, which
need not come before a run's first step (:class:`ResultsStream` creates its file after it).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

import tramdyn
from tramdyn.drive.dcs import magnetic_energy
from tramdyn.io import atomic_path, partial_path
from tramdyn.sim.rhs import (
    D_COPPER_LOSS,
    D_ELECTRICAL_POWER,
    D_FX,
    D_FY,
    D_FZ,
    D_PATCHES,
    D_POWER,
    D_TORQUE_MOTOR,
    D_TORQUE_REFERENCE,
    D_TORQUE_REQUEST,
    E_COPPER_LOSS,
    E_ELECTRICAL,
    E_MOTOR,
)

if TYPE_CHECKING:
    import xarray as xr


def build_dataset(
    sim, time: np.ndarray, states: np.ndarray, diag: np.ndarray, meta: dict,
    authority: np.ndarray | None = None, driver: tuple | None = None,
):
    """Dataset from the recorded states, per-wheel diagnostics and shaft authority.

    ``driver``: (recorded driver states, stop times) of a speed-profile run
    (:data:`tramdyn.drive.speed_profile.RECORDED` columns; arrival and departure per stop).

    The Dataset is :func:`record_variables` of all the records (everything with a ``time``
    dimension) merged with :func:`run_variables` (the rest, and the attributes); a streamed run
    (:class:`ResultsStream`) writes the first window by window and the second at its end, so
    both ways give the same file.
    """
    data = record_variables(
        sim, time, states, diag, authority, None if driver is None else driver[0]
    )
    final = run_variables(
        sim, states[-1] if time.size else None, meta,
        None if driver is None else driver[1],
    )
    data.update(final)
    data.attrs.update(final.attrs)
    return data


def record_variables(
    sim, time: np.ndarray, states: np.ndarray, diag: np.ndarray,
    authority: np.ndarray | None = None, driver: np.ndarray | None = None,
) -> xr.Dataset:
    """The per-record variables (every one with a ``time`` dimension) of a slice of records.

    Each depends on its own record only (states, diagnostics, authority, driver columns, and
    the track under the axles), so that a stream of windows of records gives, concatenated,
    the variables of the whole run. Anything that needs the whole run (integrals, events,
    extremes) belongs to :func:`run_variables` or must come from the final state.
    """
    import xarray as xr

    vehicle = sim.vehicle
    nb = vehicle.n_bodies
    na = vehicle.n_axles
    wheels = vehicle.wheel_names
    axles = vehicle.axle_names
    bogies = vehicle.bogie_names
    speed = states[:, sim.index_speed]
    position = states[:, sim.index_s]
    spin_index = vehicle.axle_spin.reshape(-1)  # left, right of each axle
    wheel_speed = states[:, 12 * nb + spin_index]
    axle_offset = vehicle.body_x0[vehicle.axle_body]
    axle_s = position[:, None] + axle_offset[None, :]
    curvature = sim.layout.state(axle_s).curvature
    lateral = states[:, 6 * vehicle.axle_body + 1]
    yaw = states[:, 6 * vehicle.axle_body + 5]
    fy = diag[:, :, D_FY]
    fz = diag[:, :, D_FZ]
    # Y/Q with the sign that makes a flange (or guard-free climbing) force positive:
    # the rail pushes the left wheel to -y and the right wheel to +y
    side_sign = np.tile([-1.0, 1.0], na)
    with np.errstate(divide="ignore", invalid="ignore"):
        y_over_q = np.where(fz > 1.0, side_sign * fy / fz, 0.0)
        wear_number = diag[:, :, D_POWER] / np.maximum(np.abs(speed[:, None]), 1e-3)
    shaft = authority if authority is not None else np.zeros((time.size, len(bogies)))
    data = xr.Dataset(
        {
            "lateral_force": (
                ("time", "wheel"),
                fy,
                _a("N", "lateral wheel-rail force on the wheel, track frame, + left"),
            ),
            "longitudinal_force": (
                ("time", "wheel"),
                diag[:, :, D_FX],
                _a("N", "longitudinal contact force on the wheel"),
            ),
            "vertical_force": (("time", "wheel"), fz, _a("N", "vertical contact force")),
            "frictional_power": (
                ("time", "wheel"),
                diag[:, :, D_POWER],
                _a("W", "power dissipated by creep forces, all patches"),
            ),
            "wheel_speed": (("time", "wheel"), wheel_speed, _a("rad/s", "wheel angular speed")),
            "torque_reference": (
                ("time", "wheel"),
                diag[:, :, D_TORQUE_REFERENCE],
                _a("N m", "reference torque sent to the drive"),
            ),
            "torque_request": (
                ("time", "wheel"),
                diag[:, :, D_TORQUE_REQUEST],
                _a("N m", "torque the driver and the electric shaft ask for, before the "
                          "drive's limit (the EDCS watches its trailing-axle difference)"),
            ),
            "torque_motor": (
                ("time", "wheel"),
                diag[:, :, D_TORQUE_MOTOR],
                _a("N m", "electromagnetic torque (the applied torque without drives)"),
            ),
            "shaft_active": (
                ("time", "bogie"),
                shaft,
                _a("1", "electric-shaft authority (1 = electric shaft on)"),
            ),
            "axle_lateral_displacement": (
                ("time", "axle"),
                lateral,
                _a("m", "axle lateral displacement relative to track"),
            ),
            "axle_yaw": (("time", "axle"), yaw, _a("rad", "axle yaw angle relative to track")),
            "axle_curvature": (
                ("time", "axle"),
                curvature,
                _a("1/m", "track curvature under the axle (+ left curve)"),
            ),
            "vehicle_speed": (("time",), speed, _a("m/s", "forward speed")),
            "vehicle_position": (
                ("time",),
                position,
                _a("m", "track position of the first carbody centre"),
            ),
            "derailment_quotient": (
                ("time", "wheel"),
                y_over_q,
                _a("1", "Y/Q, + when the rail pushes the wheel towards the track centre"),
            ),
            "wear_number": (
                ("time", "wheel"),
                wear_number,
                _a("N", "T gamma: frictional power over speed"),
            ),
            "contact_patches": (
                ("time", "wheel"),
                diag[:, :, D_PATCHES],
                _a("1", "number of loaded contact patches (0 to N_SLOTS = 4)"),
            ),
        },
        coords={
            "time": ("time", time, _a("s", "time")),
            "wheel": wheels,
            "axle": axles,
            # known before the first step: a streamed file has it from its creation on
            "axle_offset": (
                "axle", axle_offset,
                _a("m", "axle position along the track relative to vehicle_position"),
            ),
            "bogie": bogies,
        },
    )
    _add_electrical_records(data, sim, states, diag)
    if driver is not None:
        _add_driver_records(data, driver)
    return data


def run_variables(
    sim, final_state: np.ndarray | None, meta: dict, stop_times: np.ndarray | None = None,
    route: bool = True,
) -> xr.Dataset:
    """What a run has once, at its end: the frictional energy and, with hub motors, the
    electrical, copper-loss and motor energies (from the final recorded state, whose energy
    states integrate the powers from t = 0), the EDCS events, the route and
    segments (unless ``route`` is false: a streamed file has them from its start), the stops,
    and the attributes."""
    import xarray as xr

    vehicle = sim.vehicle
    na = vehicle.n_axles
    bogies = vehicle.bogie_names
    energy = (
        final_state[sim.index_energy : sim.index_energy + 2 * na]
        if final_state is not None else np.zeros(2 * na)
    )
    events = meta.get("events", [])
    data = xr.Dataset(
        {
            "frictional_energy": (
                ("wheel",),
                energy,
                _a("J", "time integral of the frictional power over the run"),
            ),
            "edcs_event_time": (("event",), np.array([e[0] for e in events], dtype=float),
                                _a("s", "EDCS switching time")),
            "edcs_event_bogie": (("event",), np.array([bogies[e[1]] for e in events], dtype=str),
                                 _a("-", "bogie")),
            "edcs_event_kind": (("event",), np.array([e[2] for e in events], dtype=str),
                                _a("-", "off / on")),
        },
        coords={"wheel": vehicle.wheel_names},
    )
    _add_electrical_energy(data, sim, final_state)
    data.attrs.update(run_attributes(sim, meta))
    if route:
        _add_route(data, sim)
    if stop_times is not None:
        _add_stops(data, sim, stop_times)
    return data


def run_attributes(sim, meta: dict) -> dict:
    """The Dataset's attributes (DESIGN.md results contract) from a run's ``meta``."""
    attrs = {
        "scenario": meta["scenario"],
        "config": json.dumps(meta["config"], default=str),
        "tramdyn_version": tramdyn.__version__,
        "status": meta["status"],
        "wall_time_s": float(meta["wall_time_s"]),
        "compile_time_s": float(meta["compile_time_s"]),
        "setup_time_s": float(meta["setup_time_s"]),
        "n_steps": int(meta["n_steps"]),
        "n_rhs": int(meta.get("n_rhs", 0)),
        "n_jacobians": int(meta.get("n_jacobians", 0)),
        "n_singular_blocks": int(meta.get("n_singular_blocks", 0)),
        "n_rechecks": int(meta.get("n_rechecks", 0)),
        "time_step_s": float(meta["time_step_s"]),
        "integrator": meta["integrator"],
        "output_rate_hz": float(meta["output_rate_hz"]),
        "vehicle": sim.vehicle.name,
        "load": sim.vehicle.load,
    }
    # step statistics (every method) and the error-controlled method's settings
    for key in STEP_ATTRS:
        if key in meta:
            attrs[key] = meta[key]
    attrs["run_end"] = meta.get("run_end", "duration")
    if "edcs_events_lost" in meta:  # edcs runs: switchings past the buffer's capacity
        attrs["edcs_events_lost"] = int(meta["edcs_events_lost"])
    return attrs


def _add_electrical_records(data: xr.Dataset, sim, states: np.ndarray,
                            diag: np.ndarray) -> None:
    """The motors' side per record, with hub motors only (``escs``, ``edcs``; absent
    otherwise): the power at the terminals, the copper losses, the shaft power and the
    currents. Each depends on its own record only (see :func:`record_variables`)."""
    import xarray as xr

    if not sim.drive.motors:
        return
    vehicle = sim.vehicle
    wheel_speed = states[:, 12 * vehicle.n_bodies + vehicle.axle_spin.reshape(-1)]
    layout = sim.drive_layout
    drive = states[:, sim.index_drive : sim.index_drive + layout.size]
    series = {
        "electrical_power": (diag[:, :, D_ELECTRICAL_POWER], "W",
                             "power into the motor at its terminals, v_d i_d + v_q i_q "
                             "(- when regenerating)"),
        "copper_loss_power": (diag[:, :, D_COPPER_LOSS], "W",
                              "copper losses of the motor, R_s (i_d^2 + i_q^2)"),
        "motor_power": (diag[:, :, D_TORQUE_MOTOR] * wheel_speed, "W",
                        "mechanical power of the motor on its wheel, T_m w (- when braking)"),
        "motor_current_d": (drive[:, layout.currents_d], "A",
                            "d-axis motor current (power-invariant dq frame)"),
        "motor_current_q": (drive[:, layout.currents_q], "A",
                            "q-axis motor current (power-invariant dq frame)"),
    }
    for name, (values, units, long_name) in series.items():
        data[name] = xr.Variable(("time", "wheel"), values, _a(units, long_name))


def _add_electrical_energy(data: xr.Dataset, sim, final_state: np.ndarray | None) -> None:
    """The motors' energies per wheel from the start of the run up to the final recorded
    state (its integrated energy states), with hub motors only."""
    import xarray as xr

    if not sim.drive.motors:
        return
    n_wheels = 2 * sim.vehicle.n_axles
    layout = sim.drive_layout
    last = final_state if final_state is not None else np.zeros(sim.n_state)
    start = sim.index_electrical

    def energy(kind: int) -> np.ndarray:
        return last[start + kind * n_wheels : start + (kind + 1) * n_wheels]

    # the electrical energy's state leaves out the magnetic energy stored (see rhs.E_ELECTRICAL)
    drive_last = last[sim.index_drive : sim.index_drive + layout.size]
    stored = magnetic_energy(drive_last[layout.currents_d], drive_last[layout.currents_q],
                             sim._drive_params)
    totals = {
        "electrical_energy": (E_ELECTRICAL, "time integral of the electrical power"),
        "copper_loss_energy": (E_COPPER_LOSS, "time integral of the copper losses"),
        "motor_energy": (E_MOTOR, "time integral of the motor's mechanical power"),
    }
    for name, (kind, long_name) in totals.items():
        values = energy(kind) + (stored if kind == E_ELECTRICAL else 0.0)
        data[name] = xr.Variable(("wheel",), values, _a("J", long_name + " over the run"))


#: spacing of the route geometry stored with the results [m]
ROUTE_STEP = 1.0


def _add_route(data: xr.Dataset, sim) -> None:
    """The route's geometry every metre (coordinate ``route_s``) and its segments."""
    import xarray as xr

    route = getattr(sim, "route", None)
    if route is None:
        return
    profile = route.profile(ROUTE_STEP)
    coords = {"route_s": ("route_s", profile["s"], _a("m", "position along the route"))}
    route_data = {
        "route_curvature": (("route_s",), profile["curvature"],
                            _a("1/m", "route curvature (+ left)")),
        "route_heading": (("route_s",), profile["heading"],
                          _a("rad", "heading of the centre line from the plan x axis")),
        "route_x": (("route_s",), profile["x"], _a("m", "plan-view x of the centre line")),
        "route_y": (("route_s",), profile["y"], _a("m", "plan-view y of the centre line")),
        "route_cant": (("route_s",), profile["cant"],
                       _a("rad", "cant angle, + left rail higher")),
    }
    if route.segments:
        segments = route.segments
        route_data.update({
            "segment_kind": (("segment",), np.array([g.kind for g in segments], dtype=str),
                             _a("-", "tangent, transition or curve")),
            "segment_start": (("segment",), np.array([g.start for g in segments]),
                              _a("m", "route position of the segment's start")),
            "segment_end": (("segment",), np.array([g.end for g in segments]),
                            _a("m", "route position of the segment's end")),
            "segment_radius": (("segment",), np.array([g.radius for g in segments]),
                               _a("m", "curve radius (inf: tangent or transition)")),
        })
    for name, value in route_data.items():
        data[name] = xr.Variable(*value)
    for name, value in coords.items():
        data.coords[name] = value
    data.attrs["route_source"] = route.source
    if route.smoothing_length is not None:
        data.attrs["route_smoothing_length_m"] = float(route.smoothing_length)
    data.attrs["route_start_m"] = float(route.start)
    data.attrs["route_end_m"] = float(route.end)


def _add_driver_records(data: xr.Dataset, record: np.ndarray) -> None:
    """Per record: commanded speed, limit in force, driver torque and phase."""
    import xarray as xr

    data["speed_command"] = xr.Variable(
        ("time",), record[:, 0], _a("m/s", "speed commanded by the speed-profile driver"))
    data["speed_limit"] = xr.Variable(
        ("time",), record[:, 1], _a("m/s", "lowest speed limit between the end axles"))
    data["driver_torque"] = xr.Variable(
        ("time",), record[:, 2], _a("N m", "torque per wheel the driver commands"))
    data["driver_phase"] = xr.Variable(
        ("time",), record[:, 3].astype(np.int8), _a("1", "0 running, 1 braking for a target, "
                                                     "2 standing at a stop"))


def _add_stops(data: xr.Dataset, sim, stop_times: np.ndarray) -> None:
    """Per stop of a speed-profile run: position, dwell, arrival and departure."""
    import xarray as xr

    profile = sim.drive.speed_profile
    stops = np.array(profile.stops, dtype=float).reshape(-1, 2)
    data["stop_position"] = xr.Variable(
        ("stop",), stops[:, 0], _a("m", "route position of the stop (leading axle)"))
    data["stop_dwell"] = xr.Variable(("stop",), stops[:, 1], _a("s", "dwell asked for"))
    data["stop_arrival_time"] = xr.Variable(
        ("stop",), stop_times[:, 0], _a("s", "time the vehicle came to rest at the stop"))
    data["stop_departure_time"] = xr.Variable(
        ("stop",), stop_times[:, 1], _a("s", "time the driver left the stop"))


#: optional run attributes: step statistics (accepted and rejected steps, smallest and largest
#: step [s], ...) and the tolerances of the error-controlled method
STEP_ATTRS = (
    "n_accepted", "n_rejected", "n_factorizations", "n_landings", "n_edcs_redos", "min_step_s",
    "min_free_step_s", "max_step_s", "rtol", "atol_positions", "atol_velocities", "atol_spins",
    "atol_drive", "atol_axle_vertical_velocities", "atol_axle_roll_velocities",
    "atol_currents",
    "max_step_setting_s", "position_column", "edcs_sample_time_s", "driver_sample_time_s",
)


def _a(units: str, long_name: str) -> dict:
    return {"units": units, "long_name": long_name}


def bogie_energy(data: xr.Dataset, variable: str = "frictional_energy") -> dict[str, float]:
    """An energy per bogie [J], the sum over its four wheels: by default the frictional
    energy; ``electrical_energy``, ``copper_loss_energy`` or ``motor_energy`` with motors."""
    out = {}
    for bogie in data["bogie"].values:
        wheels = [w for w in data["wheel"].values if str(w).startswith(str(bogie) + "A")]
        out[str(bogie)] = float(data[variable].sel(wheel=wheels).sum())
    return out


#: The writer: netCDF4 (the C library) writes a run's 24 variables in 28 ms where h5netcdf
#: takes 200 ms (module-a, 8 s at 200 Hz; its cost is the per-variable dimension-scale
#: bookkeeping through h5py, not the data). The files are NetCDF-4/HDF5 either way and read
#: back identical with h5netcdf (tests/sim/test_results_file.py).
WRITE_ENGINE = "netcdf4"


def write_dataset(data: xr.Dataset, path: str | Path) -> None:
    """Write NetCDF-4 atomically (temporary file, then rename)."""
    with atomic_path(path) as tmp:
        data.to_netcdf(tmp, engine=WRITE_ENGINE)


#: the status of a streamed file until its run ends (then "ok" or "failed: <reason>"): a file
#: found with it after its process has gone is from a run killed outright (SIGKILL, power
#: cut); it says "failed" so that every reader treats it as a run that did not end normally
RUNNING_STATUS = "failed: incomplete (the run is still going on, or was killed)"

#: records per HDF5 chunk along ``time`` in a streamed file (64 kB for a 16-wheel variable)
TIME_CHUNK = 512


class ResultsStream:
    """A results file written while its run runs, window by window.

    - With the first window (or at the end, or on an error, if none came), ``<stem>.partial.nc``
      (:func:`partial_path`) is created with every per-record variable
      (:func:`record_variables`) on an unlimited ``time`` dimension, the route and its
      segments, the attributes known before the first step, and the status
      :data:`RUNNING_STATUS`. Not before the first step: creating it imports xarray and writes
      the file (about 0.5 s of a warm start's 2-3 s, issue 19).
    - :meth:`append` adds a window of settled records (:class:`tramdyn.sim.records.
      RecordBuffer`) and syncs the file: the data and HDF5's metadata are on disk, so a run
      killed outright (SIGKILL, power cut) leaves a readable file holding every window before
      the one being written, marked failed (:data:`RUNNING_STATUS`).
    - :meth:`finish` adds the run-level variables and attributes (:func:`run_variables`;
      status ``ok`` or ``failed: <reason>``) and renames the file onto its final name.

    So the final name appears only when the run has ended, ok or failed, never half-written
    (the project's rule for output files, :mod:`tramdyn.io`); the partial name says what it
    is. The file stays open (and so locked by HDF5) while the run goes on: reopening it for
    every window costs time that grows with its size (40 ms at 150 MB); to look into a running
    file, read it with ``HDF5_USE_FILE_LOCKING=FALSE`` in the environment.
    """

    def __init__(self, path: str | Path, sim, meta: dict, driver: bool) -> None:
        self.path = Path(path)
        self.partial = partial_path(self.path)
        self.partial.parent.mkdir(parents=True, exist_ok=True)
        self._sim = sim
        self._driver = driver
        self._start_meta = dict(meta)  # as it is before the first step
        self._file = None
        self.last_state: np.ndarray | None = None  #: the last record's state (final energy)
        self.n_records = 0

    def _create(self) -> None:
        """Create the partial file (see the class docstring) and open it for appending."""
        import netCDF4

        sim = self._sim
        n_state, n_wheels = sim.n_state, 2 * sim.vehicle.n_axles
        from tramdyn.drive.speed_profile import RECORDED
        from tramdyn.sim.rhs import N_DIAG

        empty = record_variables(
            sim, np.zeros(0), np.zeros((0, n_state)), np.zeros((0, n_wheels, N_DIAG)),
            np.zeros((0, len(sim.vehicle.bogie_names))),
            np.zeros((0, len(RECORDED))) if self._driver else None,
        )
        # the route and its segments are known before the first step: a file left by a killed
        # run has them too (tramdyn report then tables its segments)
        _add_route(empty, sim)
        attrs = run_attributes(sim, self._start_meta)
        empty.attrs.update({k: v for k, v in attrs.items() if k in _START_ATTRS})
        empty.attrs["status"] = RUNNING_STATUS
        encoding = {
            name: {"chunksizes": (TIME_CHUNK, *variable.shape[1:])}
            for name, variable in empty.variables.items() if "time" in variable.dims
        }
        if self.partial.exists():
            self.partial.unlink()
        empty.to_netcdf(self.partial, engine=WRITE_ENGINE, unlimited_dims=["time"],
                        encoding=encoding)
        self._names = list(encoding)
        self._file = netCDF4.Dataset(self.partial, "a")
        self._file.set_auto_maskandscale(False)
        for name in self._names:
            variable = self._file.variables[name]
            # the chunk cache: the default (64 MB per variable) would fill with written chunks
            chunk_bytes = variable.dtype.itemsize * int(np.prod(variable.chunking()))
            variable.set_var_chunk_cache(size=4 * chunk_bytes, nelems=7, preemption=1.0)

    def append(self, time, states, diag, authority, driver) -> None:
        """Append a window of records and sync the file."""
        if time.size == 0:
            return
        if self._file is None:
            self._create()
        window = record_variables(self._sim, time, states, diag, authority,
                                  driver if self._driver else None)
        start, end = self.n_records, self.n_records + time.size
        for name in self._names:
            self._file.variables[name][start:end] = window[name].values
        self._file.sync()
        self.n_records = end
        self.last_state = states[-1].copy()

    def finish(self, meta: dict, stop_times: np.ndarray | None = None) -> Path:
        """Write the run-level variables and attributes, close, rename; the final path."""
        if self._file is None:
            self._create()
        self._file.close()
        final = run_variables(self._sim, self.last_state, meta,
                              stop_times if self._driver else None, route=False)
        final.to_netcdf(self.partial, mode="a", engine=WRITE_ENGINE)
        os.replace(self.partial, self.path)
        return self.path

    def abandon(self, reason: str) -> None:
        """Close after an unexpected error: the partial file keeps its records, marked failed
        (its run-level variables are missing, so it keeps its partial name)."""
        try:
            if self._file is None:
                self._create()
            if self._file.isopen():
                self._file.setncattr("status", f"failed: {reason}")
                self._file.close()
        except Exception:  # the file's state is unknown: leave it as it is
            pass


#: attributes known before the first step, written when a streamed file is created
_START_ATTRS = ("scenario", "config", "tramdyn_version", "compile_time_s", "setup_time_s",
                "time_step_s", "integrator", "output_rate_hz", "vehicle", "load")
