"""Results of a run as an xarray Dataset (the results contract of DESIGN.md) and its file I/O."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

import tramdyn
from tramdyn.io import atomic_path
from tramdyn.sim.rhs import (
    D_FX,
    D_FY,
    D_FZ,
    D_PATCHES,
    D_POWER,
    D_TORQUE_MOTOR,
    D_TORQUE_REFERENCE,
)


def build_dataset(
    sim, time: np.ndarray, states: np.ndarray, diag: np.ndarray, meta: dict,
    authority: np.ndarray | None = None,
):
    """Dataset from the recorded states, per-wheel diagnostics and shaft authority."""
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
    energy = (
        states[-1, sim.index_energy : sim.index_energy + 2 * na] if time.size else np.zeros(2 * na)
    )
    wheel_coords = {"wheel": wheels}
    events = meta.get("events", [])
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
            "frictional_energy": (
                ("wheel",),
                energy,
                _a("J", "time integral of the frictional power over the run"),
            ),
            "wheel_speed": (("time", "wheel"), wheel_speed, _a("rad/s", "wheel angular speed")),
            "torque_reference": (
                ("time", "wheel"),
                diag[:, :, D_TORQUE_REFERENCE],
                _a("N m", "reference torque sent to the drive"),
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
            "edcs_event_time": (("event",), np.array([e[0] for e in events], dtype=float),
                                _a("s", "EDCS switching time")),
            "edcs_event_bogie": (("event",), np.array([bogies[e[1]] for e in events], dtype=str),
                                 _a("-", "bogie")),
            "edcs_event_kind": (("event",), np.array([e[2] for e in events], dtype=str),
                                _a("-", "off / on")),
        },
        coords={
            "time": ("time", time, _a("s", "time")),
            **wheel_coords,
            "axle": axles,
            "bogie": bogies,
        },
    )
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
        "vehicle": vehicle.name,
        "load": vehicle.load,
    }
    # step statistics (every method) and the error-controlled method's settings
    for key in STEP_ATTRS:
        if key in meta:
            attrs[key] = meta[key]
    data.attrs.update(attrs)
    return data


#: optional run attributes: step statistics (accepted and rejected steps, smallest and largest
#: step [s], ...) and the tolerances of the error-controlled method
STEP_ATTRS = (
    "n_accepted", "n_rejected", "n_factorizations", "n_landings", "n_edcs_redos", "min_step_s",
    "min_free_step_s", "max_step_s", "rtol", "atol_positions", "atol_velocities", "atol_spins",
    "atol_drive", "max_step_setting_s", "edcs_sample_time_s",
)


def _a(units: str, long_name: str) -> dict:
    return {"units": units, "long_name": long_name}


def bogie_energy(data: xr.Dataset) -> dict[str, float]:
    """Frictional energy per bogie [J] (sum over its four wheels)."""
    out = {}
    for bogie in data["bogie"].values:
        wheels = [w for w in data["wheel"].values if str(w).startswith(str(bogie) + "A")]
        out[str(bogie)] = float(data["frictional_energy"].sel(wheel=wheels).sum())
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
