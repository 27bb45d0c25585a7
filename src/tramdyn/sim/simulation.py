"""``Simulation``: joins vehicle, track, drive and solver, and runs them.

The objects here prepare plain arrays once (contact-geometry tables, element tables, track
arrays) and hand them to the numba core (:mod:`tramdyn.sim.rhs`, :mod:`tramdyn.sim.integrate`);
nothing of this layer runs inside the time-step loop.
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tramdyn.contact.creep_force import CREEP_LAW_NAMES
from tramdyn.contact.geometry import ContactGeometry, GridSetup, TrackSetup, WheelsetSetup
from tramdyn.contact.hertz import combined_modulus
from tramdyn.drive.dcs import AXLE_STATES, WHEEL_STATES, DriveLayout
from tramdyn.errors import ComputationError, InputError
from tramdyn.io import InterruptNotes, atomic_path
from tramdyn.sim.integrate import (
    C_ACCEPTED,
    C_EDCS_REDOS,
    C_FACTOR_FAILURES,
    C_FACTORIZATIONS,
    C_JACOBIANS,
    C_LANDINGS,
    C_REJECTED,
    C_RHS,
    METHOD_RK4,
    METHOD_ROSENBROCK,
    N_COUNTERS,
    ROSENBROCK_METHODS,
    allocate,
    allocate_blocks,
    rosenbrock_tableau,
    run_chunk,
)
from tramdyn.sim.integrate import METHODS as FIXED_METHODS
from tramdyn.sim.records import RecordBuffer
from tramdyn.sim.rhs import (
    N_DIAG,
    N_FRAME_COLUMNS,
    N_MOTOR_ENERGIES,
    rest_velocities,
    rhs,
    work_array,
)
from tramdyn.track.irregularity import Irregularity
from tramdyn.track.layout import TrackLayout
from tramdyn.vehicle.model import (
    AXLE_IRW,
    BODY_AXLE,
    DOF_PITCH,
    DOF_ROLL,
    DOF_X,
    DOF_Y,
    DOF_Z,
    VehicleModel,
)

STATUS_TEXT = {
    1: "diverged (NaN or infinite state)",
    2: "derailment: a wheel left the tabulated lateral range (flange climb or wheel off the rail)",
    3: "derailment: Y/Q above the limit over the set distance",
    4: "diverged (the error-controlled step fell below solver.min_step)",
    5: "internal error: the record buffer was too small for a chunk",
}

#: the error-controlled methods (tramdyn.sim.adaptive); the default comes first
ADAPTIVE_METHODS = ("ros2-adaptive", "ros34pw2-adaptive")
METHODS = ADAPTIVE_METHODS + FIXED_METHODS

#: simulated seconds of records a streamed run holds before writing them (tram35 ``edcs`` at
#: 200 Hz: 1000 records, 4 MB; a hard kill loses at most this much of the run)
STREAM_WINDOW = 5.0


INTEGRATOR_TEXT = {
    "ros34pw2-adaptive": (
        "ros34pw2-adaptive (Rosenbrock-W, order 3, error-controlled step with the embedded "
        "order-2 solution, per-axle Jacobian blocks)"
    ),
    "ros2-adaptive": (
        "ros2-adaptive (Rosenbrock-W, order 2, error-controlled step with the embedded "
        "order-1 solution, per-axle Jacobian blocks)"
    ),
    "ros2": "ros2 (Rosenbrock-W, order 2, fixed step, per-axle Jacobian blocks)",
    "ros34pw2": "ros34pw2 (Rosenbrock-W, order 3, fixed step, per-axle Jacobian blocks)",
    "rk4": "rk4 (fixed step)",
}


@dataclass(frozen=True)
class SolverSpec:
    """Time-step settings."""

    #: "ros2-adaptive": error-controlled ROS2 (default, :mod:`tramdyn.sim.adaptive`);
    #: "ros34pw2-adaptive": error-controlled ROS34PW2; fixed steps: "ros2", "ros34pw2"
    #: (Rosenbrock-W with per-axle Jacobian blocks), "rk4" (classical explicit Runge-Kutta,
    #: the tight reference of the accuracy checks)
    method: str = "ros2-adaptive"
    #: [s]; fixed-step methods: the step (None: chosen from the speed, ``auto_time_step``);
    #: adaptive: the first step (None: ``FIRST_STEP``)
    time_step: float | None = None
    #: Rosenbrock methods: longest simulated time between two updates of the Jacobian blocks [s]
    jacobian_interval: float = 0.1
    output_rate: float = 200.0  #: recorded samples per second [Hz]
    chunk: float = 0.25  #: simulated seconds between progress reports [s]
    #: derailment criterion: Y/Q above ``yq_limit`` over ``yq_distance`` metres stops the run
    yq_limit: float = 1.5
    yq_distance: float = 2.0
    #: adaptive: relative tolerance of the body coordinates, body velocities and drive states,
    #: and absolute tolerances by state group (``tolerance_arrays``). Chosen from a scan against
    #: rk4 at 1/24 ms (issue 19: frictional energy per bogie within 0.2 % and B1's single-wheel
    #: peaks within 3 % on ``edcs``, tram35 and module-a; IRW tangent energy within 2 % on
    #: seeds 1-3; docs/performance.md): the body velocities' atol is the one that matters (at
    #: 3e-4 m/s seed 2's B1 energy is +3.2 %, at 1e-4 +0.14 %, the axles' vertical velocities
    #: then setting the step); spins and drive states at 1e-3 changed no result by more than
    #: 0.1 % and saved 8 % of the steps on tram35 ``edcs`` (the scan was made on the model
    #: before issue 16's data; on today's, the same setting gives 0.02 %, 1.9 % and 0.24 %
    #: against the three targets, and 0.032 %, 1.87 % and 0.72 % with the axle groups below)
    rtol: float = 3e-3
    atol_positions: float = 3e-6  #: body coordinates and vehicle position [m, rad]
    #: body velocities and vehicle speed [m/s, rad/s]: 1e-4 m/s is a creepage of 1e-5 at
    #: 10 m/s, 5 % of an IRW's creepages on tangent track; the axles' vertical and roll
    #: velocities (the Hertz contact modes) set the step with it. 5e-5 since the spline rails
    #: (IRW tangent seed 3: 1.5-2.2 % at 1e-4, 0.60 % at 5e-5; the scenario schema)
    atol_velocities: float = 5e-5
    #: wheel spins [rad/s] (a creepage of 3e-5 at 10 m/s; measured: the scenario schema)
    atol_spins: float = 1e-3
    atol_drive: float = 3e-4  #: drive states, as a fraction of each one's scale [-]
    #: the axles' vertical velocities [m/s] and roll velocities [rad/s] (None:
    #: ``atol_velocities``). Each velocity's atol is the one that moves the slip velocity at a
    #: tread contact by about 1e-4 m/s, as the spins' former 3e-4 rad/s at the rolling radius
    #: (0.33 m) does: the roll rate slides the contact point sideways at r0 Ω_x (3e-4 rad/s),
    #: the vertical velocity enters the slip only times sin γ, 0.050 on the tram wheel's tread
    #: (2e-3 m/s; its other effect, on the normal force, goes through the approach, which the
    #: coordinates' atol controls). At the velocities' 1e-4 these two groups, the axles'
    #: lightly damped Hertz contact modes (~300 Hz), set 98 % of the steps; with 2e-3 and 3e-4
    #: the right-hand sides per simulated second fall 1.42x (tram35 `edcs`), 1.56x (module-a)
    #: and 1.53x (IRW tangent, seeds 1-10) at, against rk4 at 1/24 ms, frictional energy per
    #: bogie within 0.03 % on `edcs` (0.02 % before) and IRW tangent energy within 0.72 % on
    #: seeds 1-10 (0.35 % before; the roll at 5e-4: 1.47 %, both at 1e-3: 2.0 % on seeds 1-3).
    #: The roll's mode is damped by the lateral creep force, so its dissipation is part of the
    #: frictional energy: why it may not go looser (docs/model.md, "Integration")
    atol_axle_vertical_velocities: float | None = 2e-3
    atol_axle_roll_velocities: float | None = 3e-4
    #: motor currents i_d, i_q [A] (None: ``atol_drive`` times the base current): the spins'
    #: atol through the ESCS's gain, kp / (n psi_m) x 1e-3 rad/s = 5.86 A (scenario schema)
    atol_currents: float | None = 5.86
    max_step: float = 2.5e-3  #: adaptive: longest step [s]
    min_step: float = 1e-8  #: adaptive: a rejected step below this stops the run [s]
    #: adaptive: W's column of the vehicle position s (:mod:`tramdyn.sim.adaptive`, "W"): the
    #: forces' dependence on s, the rails (irregularity, layout) moving under the wheels.
    #: Without it W leaves out (∂f/∂s)·V and ROS2's estimate on irregular track is dominated
    #: by that part; with it the right-hand sides per simulated second fall 1.7x (tram35
    #: ``edcs``), 2.0x (module-a) and 2.4x (IRW tangent, seeds 1-10) at the same targets
    #: (docs/model.md, "Integration")
    position_column: bool = True

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise InputError("solver.method", self.method, " or ".join(METHODS))
        if not 0.0 < self.jacobian_interval <= 1.0:
            raise InputError(
                "solver.jacobian_interval", self.jacobian_interval, "between 0 and 1 s"
            )
        if self.time_step is not None and not 1e-6 <= self.time_step <= 5e-3:
            raise InputError("solver.time_step", self.time_step, "between 1e-6 and 5e-3 s")
        if not 1.0 <= self.output_rate <= 20000.0:
            raise InputError("solver.output_rate", self.output_rate, "between 1 and 20000 Hz")
        if not 0.1 <= self.yq_limit <= 10.0:
            raise InputError("solver.yq_limit", self.yq_limit, "between 0.1 and 10")
        if not 0.0 < self.yq_distance <= 1000.0:
            raise InputError("solver.yq_distance", self.yq_distance, "between 0 and 1000 m")
        if not 1e-10 <= self.rtol <= 0.1:
            raise InputError("solver.rtol", self.rtol, "between 1e-10 and 0.1")
        for name in ("atol_positions", "atol_velocities", "atol_spins", "atol_drive",
                     "atol_axle_vertical_velocities", "atol_axle_roll_velocities"):
            value = getattr(self, name)
            if value is None and name.startswith("atol_axle"):
                continue
            if not 1e-14 <= value <= 1.0:
                raise InputError(f"solver.atol.{name[5:]}", value, "between 1e-14 and 1")
        if self.atol_currents is not None and not 1e-9 <= self.atol_currents <= 1000.0:
            raise InputError("solver.atol.currents", self.atol_currents,
                             "between 1e-9 and 1000 A, or null")
        if not 1e-6 <= self.max_step <= 5e-3:
            raise InputError("solver.max_step", self.max_step, "between 1e-6 and 5e-3 s")
        if not 1e-12 <= self.min_step <= 1e-5:
            raise InputError("solver.min_step", self.min_step, "between 1e-12 and 1e-5 s")
        if not isinstance(self.position_column, bool):
            raise InputError("solver.position_column", self.position_column, "true or false")

    @property
    def axle_vertical_velocity_tolerance(self) -> float:
        """atol of the axles' vertical velocities [m/s]."""
        value = self.atol_axle_vertical_velocities
        return self.atol_velocities if value is None else value

    @property
    def axle_roll_velocity_tolerance(self) -> float:
        """atol of the axles' roll velocities [rad/s]."""
        value = self.atol_axle_roll_velocities
        return self.atol_velocities if value is None else value

    @property
    def adaptive(self) -> bool:
        return self.method in ADAPTIVE_METHODS


#: first step of the adaptive method when none is given [s] (the controller grows it)
FIRST_STEP = 1e-4


def auto_time_step(speed: float, method: str = "ros2") -> float:
    """Fixed step [s] of ``method`` at a forward speed [m/s].

    rk4: 1/3 ms from 5 m/s up. On the `curve` case (tram35, 25 km/h) halving it changes the
    frictional energy of B1 by 0.001 % and its peak lateral force by 0.08 %
    (docs/validation/vehicle.md); RK4 turns unstable at about 0.6 ms on `edcs` (the creep
    damping of the wheel spins, −4500 1/s at 36 km/h).

    ros2, ros34pw2: 0.5 ms from 5 m/s up. The stiff creep and drive modes are implicit, so
    the step is set by accuracy: on `edcs` (15 s, against RK4 at 1/12 ms) the frictional
    energy of every bogie is within 0.2 % at 0.5 ms, 0.55 % at 0.75 ms and 1 % at 1 ms,
    where the flange-impact oscillations (about 160 Hz) are no longer followed
    (docs/performance.md).

    Creep damping grows as 1/V, so below 5 m/s both steps shrink in proportion.
    """
    step = 1.0 / 3000.0 if method == "rk4" else 0.5e-3
    return float(step * min(1.0, max(speed, 0.25) / 5.0))


@dataclass(frozen=True)
class DriveSpec:
    """Drives and control layers, and the driver's torque program.

    ``mode``: ``solid`` / ``irw`` apply the driver torque to the wheels directly (mechanical
    cases); ``escs`` adds the hub motors (PMSM + DCS, currents as states) and the electric shaft
    always on; ``edcs`` switches the shaft with the electronic differential. ``program`` (a
    :class:`tramdyn.drive.torque_program.TorqueProgram`) overrides the constant
    ``wheel_torque``; ``parameters`` is the drive parameter set (default ``drive-hub-motor``).
    """

    mode: str = "irw"
    wheel_torque: float = 0.0  #: constant driver torque on every wheel [N m], + traction
    program: object | None = None
    parameters: object | None = None
    #: a :class:`tramdyn.drive.speed_profile.SpeedProfile`: the driver follows its limits and
    #: stops (replaces ``wheel_torque`` and ``program``; implies variable speed)
    speed_profile: object | None = None

    def __post_init__(self) -> None:
        if self.mode not in ("solid", "irw", "escs", "edcs"):
            raise InputError("drive.mode", self.mode, "solid, irw, escs or edcs")
        if self.speed_profile is not None and (self.program is not None or self.wheel_torque):
            raise InputError("drive.speed_profile", "given with a torque program",
                             "the only driver")

    @property
    def motors(self) -> bool:
        return self.mode in ("escs", "edcs")

    def torque_program(self):
        from tramdyn.drive.torque_program import TorqueProgram

        if self.speed_profile is not None:  # its torque is set by the driver every step
            return TorqueProgram("constant", base=0.0)
        if self.program is not None:
            return self.program
        if self.wheel_torque == 0.0:
            return TorqueProgram()
        return TorqueProgram("constant", base=float(self.wheel_torque))

    def drive_parameters(self):
        if self.parameters is not None:
            return self.parameters
        from tramdyn.drive.parameters import load_drive

        return load_drive()


@functools.lru_cache(maxsize=8)
def _geometry(
    wheel: str,
    rail: str,
    flange_back: float,
    radius: float,
    gauge: float,
    gauge_height: float,
    inclination: float,
) -> ContactGeometry:
    """The contact-geometry tables of a vehicle: from memory, from the disk cache, or built.

    Building them takes about 4 s (7 yaw nodes), longer than everything else before the first
    time step of a run together, so they are kept on disk (:func:`_geometry_cache_file`).
    """
    from tramdyn.profiles.library import load_profile

    wheel_profile = load_profile(wheel, "wheel")
    rail_profile = load_profile(rail, "rail")
    setups = (
        WheelsetSetup(wheel_profile, flange_back, radius),
        TrackSetup(rail_profile, gauge, gauge_height, inclination),
        GridSetup(lateral_range=0.012, roll_range=0.02, roll_steps=9),
    )
    path = _geometry_cache_file(wheel_profile, rail_profile, setups)
    if path is not None and path.is_file():
        try:
            with path.open("rb") as handle:
                geometry = pickle.load(handle)
            if isinstance(geometry, ContactGeometry):
                return geometry
        except Exception:  # a damaged or foreign file: build afresh and replace it
            pass
    geometry = ContactGeometry.build(*setups)
    if path is not None:
        try:
            with atomic_path(path) as tmp, tmp.open("wb") as handle:
                pickle.dump(geometry, handle, protocol=pickle.HIGHEST_PROTOCOL)
        except OSError:  # a read-only cache: the tables are just not kept
            pass
    return geometry


def _geometry_cache_file(wheel_profile, rail_profile, setups) -> Path | None:
    """~/.cache/tramdyn/geometry/<package source digest>/<key>.pickle, or None when disabled
    (``TRAMDYN_GEOMETRY_CACHE=0``).

    The key hashes the tables' format version (``geometry.TABLE_FORMAT``), the profiles'
    points and every set-up number; the folder is that of the package's numba cache (its
    source digest), so a change of the code starts a new cache.
    """
    if os.environ.get("TRAMDYN_GEOMETRY_CACHE", "1") == "0":
        return None
    from tramdyn import _numba_cache_dir
    from tramdyn.contact import geometry  # looked up at call time (tests change it)

    digest = hashlib.sha256()
    digest.update(f"table format {geometry.TABLE_FORMAT}".encode())
    for profile in (wheel_profile, rail_profile):
        digest.update(np.ascontiguousarray(profile.y, dtype=float).tobytes())
        digest.update(np.ascontiguousarray(profile.z, dtype=float).tobytes())
        digest.update(repr((profile.kind, profile.flange_back_y, profile.tread_start_y)).encode())
    for setup in setups:
        digest.update(
            repr({k: v for k, v in vars(setup).items() if k not in ("wheel", "rail")}).encode()
        )
    try:
        folder = _numba_cache_dir()
    except OSError:
        return None
    return folder.parent.parent / "geometry" / folder.name / f"{digest.hexdigest()[:24]}.pickle"


def _hash_values(digest, value) -> None:
    """Feed ``value`` (arrays, numbers, strings, nested tuples and lists of them) to
    ``digest``, with its types and shapes."""
    if isinstance(value, np.ndarray):
        array = np.ascontiguousarray(value)  # the array itself when contiguous (no copy)
        digest.update(f"array {array.dtype.str} {array.shape}".encode())
        # its buffer as it is: tobytes() copied the 10 MB contact tables on every run
        digest.update(memoryview(array.reshape(-1)).cast("B"))
    elif isinstance(value, (tuple, list)):
        digest.update(f"sequence {len(value)}".encode())
        for item in value:
            _hash_values(digest, item)
    elif isinstance(value, (bool, int, float, str, np.generic)) or value is None:
        digest.update(f"{type(value).__name__} {value!r}".encode())
    else:
        raise TypeError(f"cannot hash a {type(value).__name__} for the equilibrium cache")


def _equilibrium_cache_file(sim: Simulation, fixed: dict[int, float] | None) -> Path | None:
    """~/.cache/tramdyn/equilibrium/<package source digest>/<key>.npy, or None when disabled
    (``TRAMDYN_EQUILIBRIUM_CACHE=0``); see :meth:`Simulation.equilibrium`."""
    if os.environ.get("TRAMDYN_EQUILIBRIUM_CACHE", "1") == "0":
        return None
    import platform

    import llvmlite.binding
    import scipy

    from tramdyn import _numba_cache_dir

    digest = hashlib.sha256()
    digest.update(
        f"equilibrium 1 numpy {np.__version__} scipy {scipy.__version__} "
        f"{platform.machine()} {llvmlite.binding.get_host_cpu_name()} "
        f"{llvmlite.binding.get_host_cpu_features().flatten()}".encode()
    )
    _hash_values(digest, sorted((int(k), float(v)) for k, v in (fixed or {}).items()))
    _hash_values(digest, sim.initial_guess())
    _hash_values(digest, sim._args)
    # the one structural array the first guess reads that the kernels are not handed
    _hash_values(digest, np.asarray(sim.vehicle.bogie_body))
    try:
        folder = _numba_cache_dir()
    except OSError:
        return None
    return folder.parent.parent / "equilibrium" / folder.name / f"{digest.hexdigest()[:24]}.npy"


@dataclass
class _FixedRun:
    """The arrays of one fixed-step run (:meth:`Simulation._run`), made before its first step;
    the kernel (:func:`tramdyn.sim.integrate.run_chunk`) mutates those of the state it carries
    from step to step (Jacobian state, counters, EDCS, authorities, safety, driver)."""

    dt: float  #: the step [s]
    n_steps: int
    record_every: int  #: steps between two records
    n_records: int
    chunk: int  #: steps between two progress reports
    method: int  #: METHOD_ROSENBROCK or METHOD_RK4
    rosenbrock: bool
    work: tuple  #: the kernel's work arrays (k1, k2, k3, k4, stage, diagnostics)
    blocks: tuple  #: per-axle Jacobian blocks and their factors
    tableau: tuple
    refresh_every: int  #: steps between two updates of the Jacobian blocks
    jacobian: tuple  #: :meth:`Simulation._jacobian_state`
    counters: np.ndarray
    edcs_on: bool
    buffers: object  #: tramdyn.drive.edcs.EdcsBuffers
    edcs: tuple  #: :meth:`Simulation._edcs_arguments`
    bogie_authority: np.ndarray
    safety: tuple  #: :meth:`Simulation._safety_arguments`
    driver_on: bool
    driver: tuple  #: :meth:`Simulation._driver_arguments`
    recorded_driver: np.ndarray  #: the driver states recorded


@dataclass
class _AdaptiveRun:
    """The arrays of one error-controlled run (:meth:`Simulation._run_adaptive`) that no step
    mutates (but the authorities per bogie), made before its first step."""

    interval: float  #: between two records [s]
    n_records: int
    chunk_records: int  #: the most records one call of the kernel can make
    sample_time: float  #: of the EDCS [s]
    driver_on: bool
    driver_time: float  #: the speed-profile driver's sample time [s] (1 without one)
    settings: np.ndarray  #: tramdyn.sim.adaptive P_* and the step-size controller
    tableau: tuple
    tolerance: tuple  #: (atol, rtol) per state
    position_stops: np.ndarray
    time_stops: np.ndarray
    blocks: tuple
    edcs_on: bool
    bogie_authority: np.ndarray
    recorded_driver: np.ndarray
    n_samples: int  #: EDCS samples of the run (they bound its events)


class _AdaptiveParts(NamedTuple):
    """What one error-controlled run mutates, in the kernel's argument order after the EDCS
    buffers (:func:`tramdyn.sim.adaptive.run_adaptive`)."""

    buffers: object  #: tramdyn.drive.edcs.EdcsBuffers
    edcs: tuple
    sampling: tuple
    control: np.ndarray
    work: tuple
    stops: tuple
    jacobian: tuple
    safety: tuple
    driver: tuple


@dataclass
class Simulation:
    """One run: ``Simulation(vehicle, layout, irregularity, ...).run()`` -> xarray Dataset."""

    vehicle: VehicleModel
    layout: TrackLayout
    irregularity: Irregularity
    speed: float
    duration: float
    drive: DriveSpec = field(default_factory=DriveSpec)
    solver: SolverSpec = field(default_factory=SolverSpec)
    variable_speed: bool = False
    start: float = 0.0  #: track position of the vehicle reference (first carbody) at t = 0 [m]
    creep_law: str = "she"
    scenario: str = "custom"
    config: dict = field(default_factory=dict)
    #: contact geometry; default: built from the vehicle's profiles and wheel-rail set-up
    geometry: ContactGeometry | None = None
    #: the run ends (status ok) when the leading axle passes this track position [m]
    end_position: float | None = None
    #: the :class:`tramdyn.track.route.Route` run on, for the results (its profile, segments)
    route: object | None = None
    #: adaptive method: a (rows, tramdyn.sim.adaptive.N_LOG) array that receives one row per
    #: attempted step (time, step, error norm, outcome, ...) while it has room; None: no log
    step_log: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not 0.0 < self.speed <= 40.0:
            raise InputError("speed", self.speed, "between 0 and 40 m/s")
        if not 0.0 < self.duration <= 3600.0:
            raise InputError("duration", self.duration, "between 0 and 3600 s")
        if self.creep_law not in CREEP_LAW_NAMES:
            raise InputError("creep law", self.creep_law, "she or fastsim")
        vehicle = self.vehicle
        if self.geometry is None:
            self.geometry = _geometry(
                vehicle.wheel_profile,
                vehicle.rail_profile,
                vehicle.flange_back,
                vehicle.nominal_radius,
                vehicle.gauge,
                vehicle.gauge_height,
                vehicle.inclination,
            )
        if self.drive.motors and np.any(vehicle.axle_type != AXLE_IRW):
            raise InputError(
                "drive.mode", self.drive.mode, "used with independently rotating wheels (irw)"
            )
        nb = vehicle.n_bodies
        self.index_s = 12 * nb + vehicle.n_spin
        self.index_speed = self.index_s + 1
        self.index_energy = self.index_s + 2
        self.index_drive = self.index_energy + 2 * vehicle.n_axles
        n_wheels = 2 * vehicle.n_axles
        self.drive_layout = DriveLayout(n_wheels if self.drive.motors else 0,
                                        vehicle.n_axles if self.drive.motors else 0)
        # with motors, three energies of every motor after the drive states (rhs.E_*)
        self.index_electrical = self.index_drive + self.drive_layout.size
        n_motor_energies = N_MOTOR_ENERGIES * n_wheels if self.drive.motors else 0
        self.n_state = self.index_electrical + n_motor_energies
        profile = self.drive.speed_profile
        if profile is not None:
            self.variable_speed = True
        # a speed-profile run: the step of its lowest speed limit (stops and starts are short)
        step_speed = self.speed if profile is None else min(
            max(self.speed, profile.lowest_limit), profile.lowest_limit
        )
        if self.solver.adaptive:
            self.time_step = self.solver.time_step or FIRST_STEP
        else:
            self.time_step = self.solver.time_step or auto_time_step(
                step_speed, self.solver.method
            )
        axle_x = vehicle.body_x0[vehicle.axle_body]
        # x of the leading and trailing axle from the vehicle reference (0 without axles)
        self.front_axle_x = float(axle_x.max()) if axle_x.size else 0.0
        self.rear_axle_x = float(axle_x.min()) if axle_x.size else 0.0
        self._args = self._arguments()

    # -- arrays for the numba core -----------------------------------------------------------
    def _arguments(self) -> tuple:
        vehicle = self.vehicle
        geometry = self.geometry
        tables = []
        for table in (geometry.left, geometry.right):
            u0, du, t0, dt, dyaw, values, height = table.arrays()
            lo, hi = table.u_range
            tables.append((u0, du, t0, dt, dyaw, values, height, lo + du, hi - du))
        material_constants = np.array(
            [
                geometry.taping_half_distance,
                vehicle.nominal_radius,
                vehicle.gauge,
                combined_modulus(vehicle.shear_modulus, vehicle.poisson),
                vehicle.shear_modulus,
                vehicle.poisson,
                vehicle.friction,
                vehicle.contact_damping_ratio,
            ]
        )
        nb = vehicle.n_bodies
        na = vehicle.n_axles
        n_wheels = 2 * na
        drive = self.drive
        if drive.motors:
            parameters = drive.drive_parameters()
            drive_params = parameters.drive_array()
            escs_params = parameters.escs_array()
            # the EDCS runs at every fixed step, or with adaptive steps every edcs.sample_time
            self._edcs_params = parameters.edcs_array(
                parameters.edcs.sample_time.value if self.solver.adaptive else self.time_step
            )
        else:
            from tramdyn.drive.dcs import N_DRIVE_PARAMS
            from tramdyn.drive.escs import N_ESCS_PARAMS

            drive_params = np.zeros(N_DRIVE_PARAMS)
            escs_params = np.zeros(N_ESCS_PARAMS)
            self._edcs_params = None
        self._drive_params = drive_params
        self._escs_params = escs_params
        # Every wheel spins with its hub-motor rotor, in every mode: the physical tram is the
        # same whether its drives are modelled (escs, edcs) or its torque applied directly
        # (solid, irw), so the paper's solid/IRW/drive comparisons keep the same rotating masses.
        # The vehicle set's wheel spin inertia excludes the rotor (docs/vehicle_parameters.md).
        self.spin_inertia = vehicle.spin_inertia_with_rotors(
            drive.drive_parameters().rotor_inertia
        )
        # shaft authority per axle: 1 with the electric shaft (escs; edcs starts on)
        self.axle_authority = np.full(na, 1.0 if drive.motors else 0.0)
        self.axle_wheels = np.arange(n_wheels, dtype=np.int64).reshape(na, 2)
        self.wheel_speed = np.zeros(n_wheels)
        self.torque_reference = np.zeros(n_wheels)
        # what the driver and the electric shaft ask for, before the drive's limit: the EDCS
        # watches its trailing-axle difference (paper 4.3.1)
        self.torque_request = np.zeros(n_wheels)
        self.torque_motor = np.zeros(n_wheels)
        # the right-hand side reads the driver torque from this array (the speed-profile
        # driver writes its torque into it at every step)
        self.program_array = drive.torque_program().array
        self._driver = self._driver_arrays(drive_params)
        irregularity = self.irregularity
        return (
            vehicle.body_kind,
            vehicle.body_x0,
            vehicle.body_mass,
            vehicle.body_inertia,
            vehicle.body_cg_height,
            vehicle.element_kind,
            vehicle.element_bodies,
            vehicle.element_points,
            vehicle.element_stiffness,
            vehicle.element_damping,
            vehicle.element_clearance,
            vehicle.axle_body,
            vehicle.axle_bogie,
            vehicle.axle_spin,
            self.spin_inertia,
            tables[0],
            tables[1],
            material_constants,
            CREEP_LAW_NAMES[self.creep_law],
            tuple(self.layout.arrays),
            float(irregularity.s_start),
            float(irregularity.step),
            irregularity.spline_table,
            bool(drive.motors),
            int(self.index_drive),
            int(self.drive_layout.size),
            int(self.index_electrical),
            drive_params,
            escs_params,
            self.axle_wheels,
            self.axle_authority,
            self.program_array,
            bool(self.variable_speed),
            np.array(vehicle.running_resistance, dtype=float),
            np.zeros((nb, N_FRAME_COLUMNS)),
            np.zeros((nb, 3)),
            np.zeros((nb, 3)),
            np.zeros(vehicle.n_spin),
            work_array(),
            self.wheel_speed,
            self.torque_reference,
            self.torque_request,
            self.torque_motor,
        )

    def _driver_arrays(self, drive_params: np.ndarray) -> tuple:
        """(parameters, limit s, limit speeds, stop s, dwells, initial state) of the
        speed-profile driver; placeholders of the same types without one."""
        from tramdyn.drive.speed_profile import N_PARAMS, N_STATE

        profile = self.drive.speed_profile
        if profile is None:
            return (np.zeros(N_PARAMS), np.zeros(1), np.ones(1), np.zeros(0), np.zeros(0),
                    np.zeros(N_STATE))
        vehicle = self.vehicle
        radius = float(vehicle.nominal_radius)
        spin = 0.0
        for a in range(vehicle.n_axles):
            solid = vehicle.axle_spin[a, 0] == vehicle.axle_spin[a, 1]
            spin += self.spin_inertia[a, 0] if solid else self.spin_inertia[a].sum()
        mass = float(vehicle.body_mass.sum()) + spin / radius**2
        torque_limit = float(self.drive.drive_parameters().motor.torque_limit.value)
        arrays = profile.arrays(
            mass, radius, 2 * vehicle.n_axles, self.front_axle_x, self.rear_axle_x,
            torque_limit, tuple(vehicle.running_resistance),
        )
        return (*arrays, profile.initial_state(self.speed, self.start + self.front_axle_x))

    @property
    def rhs_arguments(self) -> tuple:
        """The arguments of :func:`tramdyn.sim.rhs.rhs` between ``(t, state, dstate)`` and
        ``diagnostics``, for driving the right-hand side from outside the engine's integrators
        (e.g. ``scipy.integrate.solve_ivp``): ``rhs(t, state, dstate, *sim.rhs_arguments,
        diagnostics)`` fills ``dstate`` and ``diagnostics`` (``n_wheels x N_DIAG``) and returns
        the status, as :meth:`evaluate` does in one call.

        The arrays are the simulation's own, not copies: what a run writes into them (the
        shafts' authority, the drives' torques) is what the next call sees.
        """
        return self._args

    def evaluate(self, state: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray, int]:
        """(dstate, per-wheel diagnostics, status) at one state: for tests and equilibrium."""
        dstate = np.zeros(self.n_state)
        diagnostics = np.zeros((2 * self.vehicle.n_axles, N_DIAG))
        status = rhs(t, state, dstate, *self._args, diagnostics)
        return dstate, diagnostics, int(status)

    # -- initial state -------------------------------------------------------------------------
    def initial_guess(self) -> np.ndarray:
        vehicle = self.vehicle
        state = np.zeros(self.n_state)
        state[self.index_s] = self.start
        state[self.index_speed] = self.speed
        nb = vehicle.n_bodies
        spin = self.speed / vehicle.nominal_radius
        state[12 * nb : 12 * nb + vehicle.n_spin] = spin
        self.set_rest_velocities(state)
        if self.drive.motors:
            # motors in their steady state for the driver torque at t = 0, shaft filters settled
            from tramdyn.drive.dcs import steady_drive_state
            from tramdyn.drive.escs import initialise_escs_state
            from tramdyn.drive.torque_program import driver_torque

            drive = state[self.index_drive :]
            speeds = np.full(2 * vehicle.n_axles, spin)
            torque = driver_torque(0.0, self.start, self.program_array)
            steady_drive_state(drive, speeds, np.full(speeds.size, torque), self._drive_params)
            initialise_escs_state(drive, speeds, self.axle_wheels)
            # the electrical-energy state starts at minus the magnetic energy (rhs.E_ELECTRICAL)
            from tramdyn.drive.dcs import magnetic_energy

            layout = self.drive_layout
            n = layout.n_wheels
            state[self.index_electrical : self.index_electrical + n] = -magnetic_energy(
                drive[layout.currents_d], drive[layout.currents_q], self._drive_params
            )
        return state

    def set_rest_velocities(self, state: np.ndarray) -> None:
        """Set the bodies' (absolute) velocity states of ``state`` to rest relative to their
        track frames at its coordinates, position and speed (zero on tangent track)."""
        nb = self.vehicle.n_bodies
        velocities = state[6 * nb : 12 * nb]
        rest_velocities(
            state[: 6 * nb], velocities, float(state[self.index_s]),
            float(state[self.index_speed]), self.vehicle.body_kind, self.vehicle.body_x0,
            self.vehicle.body_cg_height, tuple(self.layout.arrays),
        )
        state[6 * nb : 12 * nb] = velocities

    def static_first_guess(self, state: np.ndarray) -> np.ndarray:
        """``state`` with the bodies' heights and the axles' roll of a vehicle standing on its
        wheels: the start of :meth:`equilibrium`.

        Each axle takes the rigid contact of the tables at its lateral position
        (:meth:`ContactGeometry.rigid`: the roll and height at which both wheels just touch)
        and sinks by the Hertz approach of the mean static wheel load; each bogie stands on its
        axles with its primary springs compressed by the mean load above them, each carbody on
        the bogies with the secondary springs compressed likewise (a module B lower by its
        articulations' deflection under its weight). A common guess of −0.08 mm started S1002
        on UIC60 1:40 at r0 = 0.33 m (rigid contact 0.18 mm below the nominal height) with the
        wheels in the air, where the solver found no way down.
        """
        from tramdyn.contact.geometry import (
            Q_RAIL_CURVATURE_Y,
            Q_WHEEL_CURVATURE_X,
            Q_WHEEL_CURVATURE_Y,
        )
        from tramdyn.contact.hertz import hertz_from_load
        from tramdyn.sim.rhs import GRAVITY
        from tramdyn.vehicle.model import BODY_BOGIE, BODY_CARBODY, ELEMENT_SPRING

        vehicle = self.vehicle
        state = np.array(state, dtype=float)
        kind, mass = vehicle.body_kind, vehicle.body_mass
        e_star = combined_modulus(vehicle.shear_modulus, vehicle.poisson)
        wheel_load = mass.sum() * GRAVITY / (2 * vehicle.n_axles)
        for a in range(vehicle.n_axles):
            o = 6 * int(vehicle.axle_body[a])
            try:
                contact = self.geometry.rigid(float(state[o + 1]), exact=False)
            except ComputationError:  # no rigid contact at this offset: leave it to the solver
                continue
            approach = 0.0
            for point in (contact.left, contact.right):
                row = point.candidates[point.slot]
                cos_angle = np.cos(point.contact_angle)
                _, _, delta = hertz_from_load(
                    0.5 * row[Q_WHEEL_CURVATURE_X],
                    0.5 * (row[Q_WHEEL_CURVATURE_Y] + row[Q_RAIL_CURVATURE_Y]),
                    wheel_load / cos_angle,
                    e_star,
                )
                approach += 0.5 * delta / cos_angle  # normal approach -> vertical
            state[o + DOF_Z] = contact.z - approach
            state[o + DOF_ROLL] = contact.roll

        def stiffness_between(lower: int, upper_kind: int) -> float:
            """Vertical stiffness of the springs between body ``lower`` and bodies above."""
            total = 0.0
            for e in range(vehicle.element_kind.size):
                i, j = vehicle.element_bodies[e]
                if vehicle.element_kind[e] != ELEMENT_SPRING or min(i, j) < 0:
                    continue
                if lower in (i, j) and upper_kind in (kind[i], kind[j]):
                    total += vehicle.element_stiffness[e, 2]
            return total

        bogies = [int(b) for b in vehicle.bogie_body if kind[b] == BODY_BOGIE]
        if not bogies:  # a lone wheelset (test rigs)
            return state
        above_primary = (mass.sum() - mass[kind == BODY_AXLE].sum()) * GRAVITY / len(bogies)
        above_secondary = mass[kind == BODY_CARBODY].sum() * GRAVITY / len(bogies)
        seats = []
        for b in bogies:
            axles = [int(vehicle.axle_body[a]) for a in np.flatnonzero(vehicle.axle_bogie == b)]
            primary = stiffness_between(b, BODY_AXLE)
            sag = above_primary / primary if primary > 0.0 else 0.0
            state[6 * b + DOF_Z] = np.mean([state[6 * k + DOF_Z] for k in axles]) - sag
            secondary = stiffness_between(b, BODY_CARBODY)
            seats.append(
                state[6 * b + DOF_Z] - (above_secondary / secondary if secondary > 0.0 else 0.0)
            )
        # carbodies on their bogies at the mean seat; a carbody without secondary springs
        # (module B) hangs on its articulations, which deflect by its weight
        seat = float(np.mean(seats))
        for b in np.flatnonzero(kind == BODY_CARBODY):
            state[6 * b + DOF_Z] = seat
            if stiffness_between(int(b), BODY_BOGIE) == 0.0:
                joints = stiffness_between(int(b), BODY_CARBODY)
                state[6 * b + DOF_Z] -= mass[b] * GRAVITY / joints if joints > 0.0 else 0.0
        return state

    def equilibrium(self, fixed: dict[int, float] | None = None) -> np.ndarray:
        """:meth:`solve_equilibrium`, kept on disk (:func:`_equilibrium_cache_file`): the same
        numbers in give the same state back without solving again.

        The solve takes about 0.7 s on tram35 (some 12000 right-hand sides: hybr stalls near
        1e-4 g on the bilinear tables and Levenberg-Marquardt finishes), a third of a warm
        start. The key hashes every number the solve reads (the initial guess, every array and
        value handed to the kernels, ``fixed``), the numpy and scipy versions and the CPU; the
        folder is that of the package's numba cache (its source digest), so changed code
        starts afresh. A state read back is the array the solve returned, bit for bit. The
        kernels' work arrays count as they are: a simulation that has run before solves again
        (a new one of the same scenario, e.g. the next ``tramdyn run``, reads the state back).
        """
        path = _equilibrium_cache_file(self, fixed)
        if path is not None and path.is_file():
            try:
                state = np.load(path, allow_pickle=False)
                if state.shape == (self.n_state,) and state.dtype == np.float64:
                    return state
            except (OSError, ValueError):  # a damaged file: solve again and replace it
                pass
        state = self.solve_equilibrium(fixed)
        if path is not None:
            try:
                with atomic_path(path) as tmp, tmp.open("wb") as handle:
                    np.save(handle, state, allow_pickle=False)
            except OSError:  # a read-only cache: the state is just not kept
                pass
        return state

    def solve_equilibrium(self, fixed: dict[int, float] | None = None) -> np.ndarray:
        """Static equilibrium at the start position and speed (velocities zero, free rolling).

        Unknowns: every body coordinate except the axles' pitch, the first body's x (the
        vehicle's position, see below) and the coordinates in ``fixed`` (state index -> value,
        e.g. an imposed lateral offset), and the wheel spins
        (free rolling: zero spin acceleration). Solved with scipy's hybrid Powell method on the
        accelerations the right-hand side returns.
        """
        vehicle = self.vehicle
        nb = vehicle.n_bodies
        state0 = self.initial_guess()
        fixed = dict(fixed or {})
        # The bodies' x are measured in a frame that moves with the vehicle's acceleration, so
        # their mass-weighted x accelerations sum to zero identically: one x equation is
        # redundant and a common x shift of the whole vehicle is free. Body 0's x is held (at
        # its start value) and its equation dropped, which makes the system square and regular.
        # Without it hybr stalled on the singular Jacobian once the driver torque loads the x
        # equations (tram35, full load, braking 863 N m at 12.6 m/s: residual 2.8e-3 g).
        fixed.setdefault(DOF_X, float(state0[DOF_X]))
        for index, value in fixed.items():
            state0[index] = value
        free = [
            6 * b + k
            for b in range(nb)
            for k in range(6)
            if not (vehicle.body_kind[b] == BODY_AXLE and k == DOF_PITCH) and 6 * b + k not in fixed
        ]
        spins = list(range(12 * nb, 12 * nb + vehicle.n_spin))
        residual_rows = np.array([6 * nb + i for i in free] + spins)
        spin0 = state0[spins].copy()

        def residual(x):
            state = state0.copy()
            state[free] = x[: len(free)] * 1e-3
            state[spins] = spin0 * (1.0 + 1e-3 * x[len(free) :])
            self.set_rest_velocities(state)
            dstate, _, status = self.evaluate(state)
            if status == 1:
                return np.full(x.size, 1e6)
            return dstate[residual_rows] / np.where(np.arange(x.size) < len(free), 9.81, 100.0)

        # first guess: every wheel on its rail (see static_first_guess), spins at V / r0 (a
        # guess of V over the contact's rolling radius took hybr 4 times the evaluations to a
        # 1e-6 g end point on tram35, against 1e-11 g from V / r0)
        x0 = np.concatenate([self.static_first_guess(state0)[free] * 1e3, np.zeros(len(spins))])
        # imported here: scipy.optimize costs 0.6 s of every start, and a warm start reads the
        # equilibrium from its disk cache (issue 19's 1.5 s to the first step)
        from scipy.optimize import root

        solution = root(residual, x0, method="hybr", options={"xtol": 1e-11, "maxfev": 20000})
        worst = float(np.max(np.abs(residual(solution.x))))
        # Fall-backs, the best result kept: Levenberg-Marquardt from hybr's end point, and
        # only if that is still not accepted (below) from the first guess (hybr can end where
        # lm cannot leave: tram35 tare, braking 1500 N m at 12.6 m/s, 1.1e-3 g from hybr's
        # point, 2.7e-4 g from the first guess).
        for start, needed in (("hybr", 1e-6), ("first guess", 1e-3)):
            if worst <= needed:
                break
            trial = root(
                residual, solution.x if start == "hybr" else x0, method="lm",
                options={"xtol": 1e-13},
            )
            trial_worst = float(np.max(np.abs(residual(trial.x))))
            if trial_worst < worst:
                solution, worst = trial, trial_worst
        # The contact tables are interpolated bilinearly, so the residual is smooth only down
        # to ~1e-5 g; 1e-3 g (about 10 N on an axle carrying 28 kN per wheel) starts the run
        # with no visible transient.
        axle_lateral = {
            6 * int(b) + DOF_Y: 0.0
            for b in np.flatnonzero(vehicle.body_kind == BODY_AXLE)
            if 6 * int(b) + DOF_Y not in fixed
        }
        if worst > 1e-3 and axle_lateral:
            # On a conical tread an independently rotating axle has no gravitational lateral
            # stiffness (its contact angles stay equal as it moves sideways), so statics leave
            # its lateral position free and the solvers can stall on that neutral mode (tram35
            # tare, IRW, the UNI 3332 1:20 tread, mu 0.2: 1.2e-3 g). The symmetric equilibrium,
            # axles centred, is then solved, and accepted only if the held axles' own lateral
            # accelerations are within the same 1e-3 g.
            try:
                state = self.equilibrium(fixed={**fixed, **axle_lateral})
            except ComputationError:
                pass
            else:
                dstate, _, _ = self.evaluate(state)
                held = np.array([6 * nb + i for i in axle_lateral])
                if float(np.max(np.abs(dstate[held]))) / 9.81 <= 1e-3:
                    return state
        if worst > 1e-3:
            raise ComputationError(
                f"static equilibrium not found (largest residual acceleration {worst:.2e} g): "
                f"{solution.message}"
            )
        state = state0.copy()
        state[free] = solution.x[: len(free)] * 1e-3
        state[spins] = spin0 * (1.0 + 1e-3 * solution.x[len(free) :])
        self.set_rest_velocities(state)
        return state

    # -- running -------------------------------------------------------------------------------
    def run(
        self,
        progress: Callable[[float, float], None] | None = None,
        initial_state: np.ndarray | None = None,
        out: str | os.PathLike | None = None,
        window: float = STREAM_WINDOW,
    ):
        """Run from static equilibrium (or ``initial_state``); returns the results Dataset.

        Without ``out`` every record is kept in memory and the Dataset built at the end. With
        ``out`` (a NetCDF path) the results stream to that file while the run goes on
        (:class:`tramdyn.sim.results.ResultsStream`): only ``window`` simulated seconds of
        records (and the two chunks a re-check can rewind) are held, so memory does not grow
        with the run's length; the Dataset returned then reads the finished file lazily (close
        it when done). Both ways give the same file (tests/sim/test_streaming.py).
        """
        if out is not None and not window > 0.0:
            raise InputError("window", window, "a positive number of simulated seconds")
        streams: list = []  # the results stream, once made
        # Ctrl-C and SIGTERM during the time stepping stop it between two chunks
        interrupts = InterruptNotes()
        try:
            run = self._run_adaptive if self.solver.adaptive else self._run
            return run(progress, initial_state, out, window, streams, interrupts)
        except BaseException as error:  # a bug or an error while writing: keep the records
            for stream in streams:
                stream.abandon(f"{type(error).__name__}: {error}")
            raise
        finally:
            interrupts.stop()

    def _finish_run(self, meta, events, buffers, run_end, stream, records, record_index,
                    stop_times, driver_on):
        """The end of a run, for both engines: the EDCS events and their losses (``buffers``:
        None without EDCS) into ``meta``, then the results: the streamed file closed and opened,
        or the held records as a Dataset."""
        meta["events"] = events
        if buffers is not None:
            meta["edcs_events_lost"] = buffers.lost
            if buffers.lost:
                import warnings

                # stacklevel 4: the user's call of run(), through _run / _run_adaptive and here
                warnings.warn(
                    f"EDCS events: {buffers.lost} switchings after the first "
                    f"{len(events)} were not kept (buffer of tramdyn.drive.edcs.MAX_EVENTS)",
                    RuntimeWarning, stacklevel=4,
                )
        meta["run_end"] = run_end
        # imported here: xarray takes about 0.4 s to import, which need not delay the first step
        import xarray as xr

        from tramdyn.sim.results import build_dataset

        if stream is not None:
            records.flush(record_index, record_index)
            path = stream.finish(meta, stop_times)
            return xr.open_dataset(path)
        held = records.held(record_index)
        return build_dataset(
            self, *held[:3], meta, held[3], driver=(held[4], stop_times) if driver_on else None,
        )

    # -- steps both engines share ----------------------------------------------------------------
    def _start_authorities(self) -> np.ndarray:
        """Every shaft starts as the EDCS buffers do (on), also on a second run of this object
        (the authorities are arguments of the right-hand side: the equilibrium reads them);
        returns the authority per bogie."""
        bogie_authority = np.full(len(self.vehicle.bogie_names), 1.0 if self.drive.motors else 0.0)
        self.axle_authority[:] = bogie_authority[self._axle_bogie_index()]
        return bogie_authority

    def _edcs_arguments(self, buffers) -> tuple:
        """The EDCS arguments of the kernels, over ``buffers`` (:meth:`_edcs_buffers`)."""
        return (
            buffers.params, buffers.state, buffers.ring, buffers.event_time, buffers.event_bogie,
            buffers.event_kind, buffers.event_count, self._trailing_wheels(),
            self._axle_bogie_index(), self.axle_authority,
        )

    def _safety_arguments(self, n_wheels: int) -> tuple:
        """(Y/Q limit, distance [m], distance above the limit per wheel, speed index)."""
        return (
            float(self.solver.yq_limit), float(self.solver.yq_distance), np.zeros(n_wheels),
            int(self.index_speed),
        )

    def _driver_arguments(self, on: bool, driver_state: np.ndarray, stop_times: np.ndarray,
                          program: np.ndarray) -> tuple:
        """The speed-profile driver's arguments of the kernels (``on`` False: placeholders the
        kernels do not run)."""
        params, limit_s, limit_v, stop_s, stop_dwell, _ = self._driver
        return (
            on, int(self.index_s), int(self.index_speed), params, limit_s, limit_v, stop_s,
            stop_dwell, driver_state, stop_times, program, np.zeros(1), 6 * self.vehicle.n_bodies,
        )

    def _hold_start_speed(self) -> None:
        """With the speed-profile driver: start with the torque that holds the start speed."""
        if self.drive.speed_profile is None:
            return
        from tramdyn.drive.speed_profile import driver_torque_command
        from tramdyn.drive.torque_program import A_BASE

        params, driver_start = self._driver[0], self._driver[5]
        self.program_array[A_BASE] = driver_torque_command(0.0, self.speed, params,
                                                           driver_start.copy())

    def _compile_and_start(self, probe_run: Callable[[np.ndarray], None],
                           initial_state) -> tuple[np.ndarray, float, float]:
        """Compile the kernels (or load them from numba's cache) first, apart from everything
        that is timed: ``probe_run`` runs the engine a step from the initial guess; then the
        start state (static equilibrium, or ``initial_state``). Returns (start state, compile
        time [s], set-up time [s])."""
        compile_start = time.perf_counter()
        probe = self.initial_guess()
        probe_run(probe)
        self.evaluate(probe)
        compile_time = time.perf_counter() - compile_start
        setup_start = time.perf_counter()
        state = self.equilibrium() if initial_state is None else np.array(initial_state, float)
        return state, compile_time, time.perf_counter() - setup_start

    def _run_meta(self, compile_time: float, setup_time: float, time_step: float,
                  output_rate: float) -> dict:
        """The results' attributes as a run starts (the run's end updates them)."""
        return {
            "scenario": self.scenario,
            "config": self.config,
            "status": "running",
            "wall_time_s": 0.0,
            "compile_time_s": compile_time,
            "setup_time_s": setup_time,
            "n_steps": 0,
            "time_step_s": time_step,
            "integrator": INTEGRATOR_TEXT[self.solver.method],
            "output_rate_hz": output_rate,
            "speed": self.speed,
        }

    def _record_buffer(self, out, window: float, interval: float, n_records: int,
                       margin: int, meta: dict, streams: list, n_driver: int):
        """(results stream or None, record buffer) of a run of ``n_records`` records, one each
        ``interval`` seconds. Without ``out`` the buffer holds them all; with it, the
        ``window`` and ``margin`` records more (what one call can record, and what a re-check
        can rewind), never more than the whole run, and hands the rest on to the stream
        (appended to ``streams``)."""
        stream = None
        if out is None:
            rows = n_records
        else:
            from tramdyn.sim.results import ResultsStream

            window_records = max(1, int(round(window / interval)))
            rows = min(n_records, window_records + margin)
            stream = ResultsStream(out, self, meta, self.drive.speed_profile is not None)
            streams.append(stream)
        records = RecordBuffer(
            rows, self.n_state, 2 * self.vehicle.n_axles, N_DIAG, len(self.vehicle.bogie_names),
            n_driver, sink=None if stream is None else stream.append,
        )
        return stream, records

    def _past_route_end(self, state: np.ndarray) -> bool:
        """Whether the first axle has passed the route's end (where there is one)."""
        return (self.end_position is not None
                and state[self.index_s] + self.front_axle_x >= self.end_position)

    def _record_final_state(self, records: RecordBuffer, record_index: int, t: float,
                            state: np.ndarray, bogie_authority: np.ndarray,
                            driver_state: np.ndarray, recorded_driver: np.ndarray):
        """Records the final state (after the last record instant) as record ``record_index``;
        returns (the next record index, status of its evaluation)."""
        _, diag, status = self.evaluate(state, t)
        records.reserve(record_index, record_index, 1)
        row = records.row(record_index)
        records.time[row] = t
        records.state[row] = state
        records.diag[row] = diag
        records.authority[row] = bogie_authority
        records.driver[row] = driver_state[recorded_driver]
        return record_index + 1, status

    @staticmethod
    def _end_meta(meta: dict, status: int, interrupted: bool, t: float, wall_start: float,
                  counters: np.ndarray) -> str | None:
        """Puts the attributes both engines give at the end of a run into ``meta``; returns
        the failure text (None: no failure)."""
        failure = "interrupted" if interrupted else STATUS_TEXT.get(status)
        meta.update({
            "status": "ok" if failure is None else f"failed: {failure} at t = {t:.3f} s",
            "wall_time_s": time.perf_counter() - wall_start,
            "n_rhs": int(counters[C_RHS]),
            "n_jacobians": int(counters[C_JACOBIANS]),
            "n_singular_blocks": int(counters[C_FACTOR_FAILURES]),
        })
        return failure

    # -- the fixed-step engine -------------------------------------------------------------------
    def _run(self, progress, initial_state, out, window, streams: list, interrupts):
        """:meth:`run` with a fixed-step method (:mod:`tramdyn.sim.integrate`); a results
        stream it makes is appended to ``streams``; Ctrl-C and SIGTERM are noted in
        ``interrupts`` from the first step on."""
        run = self._fixed_arguments()
        state, compile_time, setup_time = self._compile_and_start(
            lambda probe: self._fixed_probe(run, probe), initial_state
        )
        meta = self._run_meta(compile_time, setup_time, run.dt,
                              1.0 / (run.record_every * run.dt))
        chunk_records = run.chunk // run.record_every + 1  # the most one chunk can record
        # the window, the previous chunk (a re-check may rewind it), this chunk and the final
        # record
        stream, records = self._record_buffer(
            out, window, run.record_every * run.dt, run.n_records, 2 * chunk_records + 1, meta,
            streams, run.recorded_driver.size,
        )
        driver_state, stop_times = run.driver[8], run.driver[9]
        wall_start = time.perf_counter()
        interrupts.start()
        t, steps_done, record_index, status, interrupted, run_end, n_rechecks = (
            self._fixed_loop(run, state, records, progress, interrupts)
        )
        if status == 0 and not interrupted and record_index < run.n_records:
            record_index, status = self._record_final_state(
                records, record_index, t, state, run.bogie_authority, driver_state,
                run.recorded_driver,
            )
        events = run.buffers.events() if run.edcs_on else []
        failure = self._end_meta(meta, status, interrupted, t, wall_start, run.counters)
        meta.update({
            "n_steps": steps_done,
            "n_rechecks": n_rechecks,
            "n_accepted": steps_done,
            "n_rejected": 0,
            "min_step_s": run.dt,
            "max_step_s": run.dt,
        })
        return self._finish_run(meta, events, run.buffers if run.edcs_on else None,
                                run_end if failure is None else "failed", stream, records,
                                record_index, stop_times, run.driver_on)

    def _fixed_arguments(self) -> _FixedRun:
        """The arrays of a fixed-step run, made before its first step."""
        from tramdyn.drive.speed_profile import RECORDED

        dt = self.time_step
        n_steps = int(round(self.duration / dt))
        record_every = max(1, int(round(1.0 / (self.solver.output_rate * dt))))
        n_wheels = 2 * self.vehicle.n_axles
        n_bogies = len(self.vehicle.bogie_names)
        rosenbrock = self.solver.method in ROSENBROCK_METHODS
        blocks = allocate_blocks(
            self.jacobian_blocks() if rosenbrock else np.full((0, 1), -1),
            self.n_state, n_wheels, self.index_speed,
            # variable speed: the speed implicit too (its row in W), else braking to rest fails
            float(self.vehicle.body_mass.sum()) if self.variable_speed and rosenbrock else 0.0,
            6 * self.vehicle.n_bodies + 6 * np.arange(self.vehicle.n_bodies),
        )
        a, c, m, stage_time, gamma = rosenbrock_tableau(
            self.solver.method if rosenbrock else "ros2"
        )
        refresh_every = max(1, int(round(self.solver.jacobian_interval / dt)))
        # (made before the authorities are reset below: it copies them as they are)
        jacobian = self._jacobian_state(refresh_every, n_wheels)
        edcs_on = self.drive.mode == "edcs"
        buffers = self._edcs_buffers(dt, n_bogies, n_steps if edcs_on else 0)
        edcs = self._edcs_arguments(buffers)
        bogie_authority = self._start_authorities()
        driver_on = self.drive.speed_profile is not None
        driver_start = self._driver[5]
        driver = self._driver_arguments(driver_on, driver_start.copy(),
                                        np.full((self._driver[3].size, 2), np.nan),
                                        self.program_array)
        self._hold_start_speed()
        return _FixedRun(
            dt=dt, n_steps=n_steps, record_every=record_every,
            n_records=n_steps // record_every + 1,
            chunk=max(1, int(round(self.solver.chunk / dt))),
            method=METHOD_ROSENBROCK if rosenbrock else METHOD_RK4, rosenbrock=rosenbrock,
            work=allocate(self.n_state, n_wheels), blocks=blocks,
            tableau=(a, c, m, stage_time, gamma, np.zeros((m.size, self.n_state))),
            refresh_every=refresh_every, jacobian=jacobian,
            counters=np.zeros(N_COUNTERS, dtype=np.int64), edcs_on=edcs_on, buffers=buffers,
            edcs=edcs, bogie_authority=bogie_authority, safety=self._safety_arguments(n_wheels),
            driver_on=driver_on, driver=driver,
            recorded_driver=np.array(RECORDED, dtype=np.int64),
        )

    def _fixed_probe(self, run: _FixedRun, probe: np.ndarray) -> None:
        """One step from ``probe`` into scratch records, to compile the kernel: what a run
        mutates is copied (the work arrays, Jacobian blocks and EDCS buffers are the run's:
        the run overwrites them before it reads them)."""
        n_wheels = 2 * self.vehicle.n_axles
        safety = run.safety
        run_chunk(
            run.method, 0.0, probe, run.dt, 1, 1, 0, 0, np.zeros(1), np.zeros((1, self.n_state)),
            np.zeros((1, n_wheels, N_DIAG)), np.zeros((1, len(self.vehicle.bogie_names))),
            self._args, *run.work, False, run.edcs, self.wheel_speed, self.torque_request,
            run.bogie_authority.copy(), (safety[0], safety[1], np.zeros(n_wheels), safety[3]),
            run.blocks, self._jacobian_state(run.refresh_every, n_wheels), run.tableau,
            np.zeros(N_COUNTERS, dtype=np.int64),
            self._driver_arguments(False, run.driver[8].copy(), run.driver[9].copy(),
                                   self.program_array.copy()),
            np.zeros((1, run.recorded_driver.size)), run.recorded_driver,
        )

    def _fixed_chunk(self, run: _FixedRun, t: float, state: np.ndarray, todo: int,
                     steps_done: int, records: RecordBuffer, record_index: int,
                     jacobian: tuple):
        """``todo`` steps from ``t``, recorded from record ``record_index`` on; returns (t,
        steps done, next record index, status)."""
        t, steps_done, row, status = run_chunk(
            run.method, t, state, run.dt, todo, run.record_every, steps_done,
            records.row(record_index), records.time, records.state, records.diag,
            records.authority, self._args, *run.work, run.edcs_on, run.edcs, self.wheel_speed,
            self.torque_request, run.bogie_authority, run.safety, run.blocks, jacobian,
            run.tableau, run.counters, run.driver, records.driver, run.recorded_driver,
        )
        return t, steps_done, records.base + row, status

    def _fixed_loop(self, run: _FixedRun, state: np.ndarray, records: RecordBuffer,
                    progress, interrupts):
        """The chunks of a fixed-step run, from t = 0 to the duration, a failure, an interrupt
        or the route's end; returns (t, steps done, next record index, status, interrupted,
        run end, re-checks)."""
        t = 0.0
        steps_done = 0
        record_index = 0  # numbered over the run; its row in the buffers: records.row(index)
        status = 0
        # Re-check of a failed Rosenbrock-W stretch. A W older than the state can miss a
        # stiffness that has grown since (a braked independent wheel leaving creep saturation):
        # that mode then grows step by step and the run "derails" within some tens of steps
        # (tram35, R 100 m, full load, braking, shaft off, from a start state shifted by 5 mm: a
        # spin went 26.8 -> 36.7 rad/s in 20 ms). So a failure is not reported at once: the
        # integrator's state at the start of the chunk before is restored and those steps are
        # integrated again with W renewed at every step (the method's L-stability then holds),
        # up to a chunk past the failure. Only a failure inside such a re-check is reported.
        driver = run.driver
        mutable = [state, run.bogie_authority, run.safety[2], driver[8], driver[9],
                   self.program_array, driver[11]]
        mutable += [item for item in run.edcs if isinstance(item, np.ndarray)]
        checkpoints: list[tuple] = []
        jacobian = run.jacobian
        every_step = (1,) + tuple(jacobian[1:])  # the same arrays, W renewed at every step
        recheck_until = -1
        n_rechecks = 0
        interrupted = False
        run_end = "duration"
        chunk, n_steps = run.chunk, run.n_steps
        while steps_done < n_steps:
            if interrupts.requested:  # Ctrl-C or SIGTERM during the chunk before
                interrupted = True
                break
            rechecking = steps_done < recheck_until
            if run.rosenbrock and not rechecking:
                checkpoints = [
                    *checkpoints[-1:],
                    (t, steps_done, record_index, [item.copy() for item in mutable]),
                ]
            todo = min(chunk, n_steps - steps_done)
            if rechecking:
                todo = min(todo, recheck_until - steps_done)
            try:
                # streamed: room for this chunk's records, handing on those that no re-check
                # can rewind any more (before the oldest checkpoint; all of them while
                # re-checking, when none is kept)
                settled = checkpoints[0][2] if checkpoints else record_index
                # (the kernel records at most one sample per record_every steps, and never
                # more than the run's n_records)
                needed = min(todo // run.record_every + 1, run.n_records - record_index)
                records.reserve(record_index, settled, needed)
                t, steps_done, record_index, status = self._fixed_chunk(
                    run, t, state, todo, steps_done, records, record_index,
                    every_step if rechecking else jacobian,
                )
                if progress is not None:
                    progress(t, self.duration)
            except KeyboardInterrupt:  # off the main thread, where signals are not noted
                interrupted = True
                break
            if status != 0 and run.rosenbrock and not rechecking and checkpoints:
                failed_at = steps_done
                t, steps_done, record_index, saved = checkpoints[0]
                for item, copy in zip(mutable, saved, strict=True):
                    item[...] = copy
                jacobian[1][0] = jacobian[0]  # renew W at the first step
                recheck_until = failed_at + chunk
                checkpoints = []
                n_rechecks += 1
                status = 0
                continue
            if status != 0:
                break
            if self._past_route_end(state):
                run_end = "route end"
                break
            if rechecking and steps_done >= recheck_until:
                jacobian[1][0] = jacobian[0]  # back to the usual interval from a fresh W
        return t, steps_done, record_index, status, interrupted, run_end, n_rechecks

    def edcs_sample_time(self) -> float:
        """The period [s] the EDCS logic runs at (the fixed step, or ``edcs.sample_time``)."""
        from tramdyn.drive.edcs import C_TIME_STEP

        params = self._edcs_params
        return float(params[C_TIME_STEP]) if params is not None else self.time_step

    def tolerance_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(atol, rtol) per state of the error-controlled method, by state group: a state's
        error estimate is compared with atol + rtol · |y|.

        Body coordinates: ``atol_positions`` [m, rad] and ``rtol``; body velocities:
        ``atol_velocities`` [m/s, rad/s] and ``rtol``, but the axles' vertical and roll
        velocities: ``atol_axle_vertical_velocities`` [m/s] and ``atol_axle_roll_velocities``
        [rad/s] (each ``atol_velocities`` when None) and ``rtol``; wheel spins:
        ``atol_spins`` [rad/s] and no relative part (a spin's size is the rolling speed, its
        error matters against the creepage); vehicle position and speed: the position and
        velocity atol, no relative part (V enters every creepage); drive states:
        ``atol_drive`` times each one's scale (the currents: ``atol_currents`` [A], or, when
        None, the base current times ``atol_drive``; 1 pu for the current controllers'
        integral parts, the torque limit for the shaft integral, 1 rad/s for its filtered
        speed difference) and ``rtol``; frictional and the motors' energies:
        not in the norm (atol inf): they integrate the others.
        """
        from tramdyn.drive.dcs import AXLE_STATES, I_D, I_Q, WHEEL_STATES, Z_D, Z_Q
        from tramdyn.drive.escs import ESCS_FILTER, ESCS_INTEGRAL

        solver = self.solver
        nb = self.vehicle.n_bodies
        atol = np.empty(self.n_state)
        rtol = np.zeros(self.n_state)
        atol[: 6 * nb] = solver.atol_positions
        rtol[: 6 * nb] = solver.rtol
        atol[6 * nb : 12 * nb] = solver.atol_velocities
        rtol[6 * nb : 12 * nb] = solver.rtol
        axle_velocities = 6 * nb + 6 * np.asarray(self.vehicle.axle_body, dtype=np.int64)
        atol[axle_velocities + DOF_Z] = solver.axle_vertical_velocity_tolerance
        atol[axle_velocities + DOF_ROLL] = solver.axle_roll_velocity_tolerance
        atol[12 * nb : self.index_s] = solver.atol_spins
        atol[self.index_s] = solver.atol_positions
        atol[self.index_speed] = solver.atol_velocities
        atol[self.index_energy : self.index_drive] = np.inf
        if self.drive.motors:
            parameters = self.drive.drive_parameters()
            base_current = float(parameters.dcs.base_current.value)
            torque_limit = float(parameters.motor.torque_limit.value)
            layout = self.drive_layout
            drive = slice(self.index_drive, self.index_electrical)
            rtol[drive] = solver.rtol
            # the motors' energies: not in the norm (they integrate the other states)
            atol[self.index_electrical : self.n_state] = np.inf
            for w in range(layout.n_wheels):
                o = self.index_drive + WHEEL_STATES * w
                atol[o + I_D] = atol[o + I_Q] = (solver.atol_drive * base_current
                                                 if solver.atol_currents is None
                                                 else solver.atol_currents)
                atol[o + Z_D] = atol[o + Z_Q] = solver.atol_drive
            for a in range(layout.n_axles):
                o = self.index_drive + layout.axle_start + AXLE_STATES * a
                atol[o + ESCS_INTEGRAL] = solver.atol_drive * torque_limit
                atol[o + ESCS_FILTER] = solver.atol_drive
        return atol, rtol

    def discontinuities(self) -> tuple[np.ndarray, np.ndarray]:
        """(vehicle positions [m], times [s]) at which the right-hand side is not smooth.

        Positions: where any body's track frame (at s + x0 of the body) passes a segment
        boundary of the layout, and the edges of position-based torque-program windows (with
        their ramps' ends); times: the same edges of time-based windows. Sorted, unique. The
        irregularity adds none: its rails are a C2 cubic spline
        (:mod:`tramdyn.track.irregularity`; the straight pieces before stepped the rails'
        slopes at every grid point, where the steps had to land).
        """
        from tramdyn.drive.torque_program import A_BASIS, BASIS_TIME

        boundaries = np.asarray(self.layout.boundaries, dtype=float)
        offsets = np.unique(np.asarray(self.vehicle.body_x0, dtype=float))
        positions = [(boundaries[:, None] - offsets[None, :]).ravel()]
        times = []
        program = self.drive.torque_program()
        edges = []
        for start, end, _ in program.windows:
            edges += [start, end]
            if program.ramp > 0.0:
                edges += [min(start + program.ramp, end), max(end - program.ramp, start)]
        if edges:
            if int(program.array[A_BASIS]) == BASIS_TIME:
                times.append(np.array(edges))
            else:
                positions.append(np.array(edges))
        position_stops = np.unique(np.concatenate(positions))
        time_stops = np.unique(np.concatenate(times)) if times else np.zeros(0)
        return position_stops, time_stops[time_stops > 0.0]

    # -- the error-controlled engine -------------------------------------------------------------
    def _run_adaptive(self, progress, initial_state, out, window, streams: list, interrupts):
        """:meth:`_run` with the error-controlled method (:mod:`tramdyn.sim.adaptive`)."""
        run = self._adaptive_arguments()
        state, compile_time, setup_time = self._compile_and_start(
            lambda probe: self._adaptive_probe(run, probe), initial_state
        )
        parts = self._adaptive_parts(run, run.driver_on)
        self._hold_start_speed()
        meta = self._run_meta(compile_time, setup_time, 0.0, self.solver.output_rate)
        # the window, this chunk and the final record (no re-check rewinds an error-controlled
        # run)
        stream, records = self._record_buffer(
            out, window, run.interval, run.n_records, run.chunk_records + 1, meta, streams,
            run.recorded_driver.size,
        )
        self._step_log_count[0] = 0
        counters = np.zeros(N_COUNTERS, dtype=np.int64)
        wall_start = time.perf_counter()
        interrupts.start()
        t, record_index, status, interrupted, run_end = self._adaptive_loop(
            run, parts, counters, state, records, progress, interrupts
        )
        driver_state, stop_times = parts.driver[8], parts.driver[9]
        if status == 0 and not interrupted and record_index < run.n_records:
            record_index, status = self._record_final_state(
                records, record_index, t, state, run.bogie_authority, driver_state,
                run.recorded_driver,
            )
        events = parts.buffers.events() if run.edcs_on else []
        failure = self._end_meta(meta, status, interrupted, t, wall_start, counters)
        self._adaptive_end_meta(meta, run, counters, parts.control, t)
        return self._finish_run(meta, events, parts.buffers if run.edcs_on else None,
                                run_end if failure is None else "failed", stream, records,
                                record_index, stop_times, run.driver_on)

    def _adaptive_arguments(self) -> _AdaptiveRun:
        """The arrays of an error-controlled run that no step mutates, made before the first."""
        from tramdyn.drive.speed_profile import RECORDED
        from tramdyn.sim.adaptive import (
            CONTROLLER,
            CONTROLLER_SLOTS,
            N_SETTINGS,
            P_DRIVER_TIME,
            P_JACOBIAN_INTERVAL,
            P_MAX_STEP,
            P_MIN_STEP,
            P_RECORD_INTERVAL,
            P_SAMPLE_TIME,
            embedded_tableau,
        )

        solver = self.solver
        n = self.n_state
        n_wheels = 2 * self.vehicle.n_axles
        interval = 1.0 / solver.output_rate
        n_records = int(np.floor(self.duration / interval + 1e-9)) + 1
        if (n_records - 1) * interval < self.duration - 1e-9:
            n_records += 1  # the final state, after the last record instant
        sample_time = self.edcs_sample_time()
        profile = self.drive.speed_profile
        driver_on = profile is not None
        driver_time = float(profile.sample_time) if driver_on else 1.0
        settings = np.zeros(N_SETTINGS)
        settings[P_MAX_STEP] = solver.max_step
        settings[P_MIN_STEP] = solver.min_step
        settings[P_JACOBIAN_INTERVAL] = solver.jacobian_interval
        settings[P_RECORD_INTERVAL] = interval
        settings[P_SAMPLE_TIME] = sample_time
        settings[P_DRIVER_TIME] = driver_time
        for key, value in CONTROLLER.items():
            if key in CONTROLLER_SLOTS:
                settings[CONTROLLER_SLOTS[key]] = value
        a, c, m, e, stage_time, gamma, order = embedded_tableau(solver.method.split("-")[0])
        position_stops, time_stops = self.discontinuities()
        blocks = allocate_blocks(
            self.jacobian_blocks(), n, n_wheels, self.index_speed,
            # variable speed: the speed implicit too (its row in W), else braking to rest fails
            float(self.vehicle.body_mass.sum()) if self.variable_speed else 0.0,
            6 * self.vehicle.n_bodies + 6 * np.arange(self.vehicle.n_bodies),
            gauss_jordan=True,
            # W's column of the vehicle position (refreshed at every position stop)
            position_index=int(self.index_s) if solver.position_column else -1,
        )
        # the most records one call can make: those up to a step (or a driver sample) past
        # the chunk's end, and the final state
        reach = solver.chunk + max(solver.max_step, driver_time if driver_on else 0.0)
        return _AdaptiveRun(
            interval=interval, n_records=n_records,
            chunk_records=int(np.ceil(reach / interval)) + 2, sample_time=sample_time,
            driver_on=driver_on, driver_time=driver_time, settings=settings,
            tableau=(a, c, m, e, stage_time, gamma, float(order), np.zeros((m.size, n))),
            tolerance=self.tolerance_arrays(), position_stops=position_stops,
            time_stops=time_stops, blocks=blocks, edcs_on=self.drive.mode == "edcs",
            bogie_authority=self._start_authorities(),
            recorded_driver=np.array(RECORDED, dtype=np.int64),
            # the EDCS runs once per sample: that many updates bound its events
            n_samples=int(np.ceil(self.duration / sample_time)) + 1,
        )

    def _adaptive_parts(self, run: _AdaptiveRun, on: bool) -> _AdaptiveParts:
        """Everything one error-controlled run mutates, from t = 0 (the compile probe has its
        own; ``on``: with the speed-profile driver)."""
        from tramdyn.sim import adaptive

        n, n_wheels = self.n_state, 2 * self.vehicle.n_axles
        n_bogies = len(self.vehicle.bogie_names)
        solver, sample_time = self.solver, run.sample_time
        buffers = self._edcs_buffers(sample_time, n_bogies, run.n_samples if run.edcs_on else 0)
        samples_per_step = int(np.ceil(solver.max_step / sample_time)) + 2
        sampling = (
            sample_time, np.zeros(1, dtype=np.int64), np.zeros(n_wheels),
            np.zeros(n_wheels), np.zeros(n_wheels), np.zeros(n_wheels),
            np.zeros_like(buffers.state), np.zeros((n_bogies, 2 * samples_per_step)),
            np.zeros(3, dtype=np.int64),
        )
        control = np.zeros(adaptive.N_CONTROL)
        control[adaptive.A_STEP] = min(self.time_step, solver.max_step)
        control[adaptive.A_MIN_STEP] = control[adaptive.A_MIN_FREE_STEP] = np.inf
        control[adaptive.A_MAX_STEP] = 0.0
        control[adaptive.A_EDCS_STOP] = -1.0
        control[adaptive.A_DRIVER_NEXT] = 0.0
        control[adaptive.A_HELD_TIME] = 0.0
        work = (
            np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
            np.zeros((n_wheels, N_DIAG)), np.zeros((n_wheels, N_DIAG)),
            np.zeros((n_wheels, N_DIAG)), np.zeros(n_wheels), np.zeros(n_wheels),
        )
        stops = (
            run.position_stops, np.zeros(1, dtype=np.int64), run.time_stops,
            np.zeros(1, dtype=np.int64), int(self.index_s), int(self.index_speed),
        )
        driver_start, stop_s = self._driver[5], self._driver[3]
        return _AdaptiveParts(
            buffers=buffers, edcs=self._edcs_arguments(buffers), sampling=sampling,
            control=control, work=work, stops=stops,
            jacobian=self._jacobian_state(1, n_wheels)[2:],
            safety=self._safety_arguments(n_wheels),
            driver=self._driver_arguments(
                on, driver_start.copy(), np.full((stop_s.size, 2), np.nan),
                self.program_array if on else self.program_array.copy(),
            ),
        )

    def _adaptive_call(self, run: _AdaptiveRun, t: float, t_end: float, final: bool,
                       state: np.ndarray, record_index: int, record_base: int, records: tuple,
                       parts: _AdaptiveParts, counters: np.ndarray):
        """Error-controlled steps from ``t`` to ``t_end`` (``final``: the run's end, a stop),
        recorded into ``records`` (times, states, diagnostics, authorities, driver states)
        from record ``record_index`` on; returns (t, next record index, status)."""
        from tramdyn.sim.adaptive import run_adaptive

        return run_adaptive(
            t, t_end, final, state, record_index, record_base, run.n_records, *records,
            run.recorded_driver, self._args, parts.work, run.edcs_on, parts.edcs,
            self.wheel_speed, self.torque_request, run.bogie_authority, parts.sampling,
            parts.safety, run.blocks, parts.jacobian, run.tableau, run.tolerance, parts.stops,
            parts.control, run.settings, counters, self.step_log, self._step_log_count,
            parts.driver,
        )

    def _adaptive_probe(self, run: _AdaptiveRun, probe: np.ndarray) -> None:
        """A microsecond from ``probe`` into scratch records and parts, to compile the kernel;
        the authorities are put back, the step log made ready for the run."""
        from tramdyn.sim.adaptive import N_LOG

        n = self.n_state
        n_wheels = 2 * self.vehicle.n_axles
        saved_authority = (self.axle_authority.copy(), run.bogie_authority.copy())
        if self.step_log is None or self.step_log.shape[1] != N_LOG:
            self.step_log = np.zeros((0, N_LOG))
        self._step_log_count = np.zeros(1, dtype=np.int64)
        self._adaptive_call(
            run, 0.0, 1e-6, True, probe, 0, 0,
            (np.zeros(1), np.zeros((1, n)), np.zeros((1, n_wheels, N_DIAG)),
             np.zeros((1, len(self.vehicle.bogie_names))),
             np.zeros((1, run.recorded_driver.size))),
            self._adaptive_parts(run, False), np.zeros(N_COUNTERS, dtype=np.int64),
        )
        self.axle_authority[...] = saved_authority[0]
        run.bogie_authority[...] = saved_authority[1]

    def _adaptive_loop(self, run: _AdaptiveRun, parts: _AdaptiveParts, counters: np.ndarray,
                       state: np.ndarray, records: RecordBuffer, progress, interrupts):
        """The chunks of an error-controlled run, from t = 0 to the duration, a failure, an
        interrupt or the route's end; returns (t, next record index, status, interrupted,
        run end)."""
        chunk = self.solver.chunk
        t = 0.0
        record_index = 0  # numbered over the run; its row in the buffers: records.row(index)
        status = 0
        interrupted = False
        run_end = "duration"
        while t < self.duration - 1e-12:
            if interrupts.requested:  # Ctrl-C or SIGTERM during the chunk before
                interrupted = True
                break
            # chunk ends are not stops (the steps run past them) except the last, the duration
            t_end = min(self.duration, t + chunk)
            final = self.duration - t_end < 0.5 * chunk
            if final:
                t_end = self.duration
            try:
                records.reserve(record_index, record_index,
                                min(run.chunk_records, run.n_records - record_index))
                t, record_index, status = self._adaptive_call(
                    run, t, t_end, final, state, record_index, records.base,
                    (records.time, records.state, records.diag, records.authority,
                     records.driver),
                    parts, counters,
                )
                if progress is not None:
                    progress(t, self.duration)
            except KeyboardInterrupt:  # off the main thread, where signals are not noted
                interrupted = True
                break
            if status != 0:
                break
            if self._past_route_end(state):
                run_end = "route end"
                break
        return t, record_index, status, interrupted, run_end

    def _adaptive_end_meta(self, meta: dict, run: _AdaptiveRun, counters: np.ndarray,
                           control: np.ndarray, t: float) -> None:
        """Puts the error-controlled run's step counts and settings into ``meta``."""
        from tramdyn.sim.adaptive import A_HELD_TIME, A_MAX_STEP, A_MIN_FREE_STEP, A_MIN_STEP

        solver = self.solver
        accepted = int(counters[C_ACCEPTED])
        moving_time = t - float(control[A_HELD_TIME])
        meta.update({
            "n_steps": accepted,
            # the mean accepted step (the attribute's meaning for the fixed-step methods),
            # over the time not held standing at stops
            "time_step_s": moving_time / accepted if accepted else 0.0,
            "n_rechecks": 0,
            "n_accepted": accepted,
            "n_rejected": int(counters[C_REJECTED]),
            "n_factorizations": int(counters[C_FACTORIZATIONS]),
            "n_landings": int(counters[C_LANDINGS]),
            "n_edcs_redos": int(counters[C_EDCS_REDOS]),
            "min_step_s": float(control[A_MIN_STEP]) if accepted else 0.0,
            "min_free_step_s": (
                float(control[A_MIN_FREE_STEP]) if np.isfinite(control[A_MIN_FREE_STEP]) else 0.0
            ),
            "max_step_s": float(control[A_MAX_STEP]),
            "rtol": solver.rtol,
            "atol_positions": solver.atol_positions,
            "atol_velocities": solver.atol_velocities,
            "atol_spins": solver.atol_spins,
            "atol_drive": solver.atol_drive,
            "atol_axle_vertical_velocities": solver.axle_vertical_velocity_tolerance,
            "atol_axle_roll_velocities": solver.axle_roll_velocity_tolerance,
            "atol_currents": (solver.atol_currents if solver.atol_currents is not None
                              else float("nan")),
            "max_step_setting_s": solver.max_step,
            "position_column": int(solver.position_column),
            "edcs_sample_time_s": run.sample_time,
        })
        if run.driver_on:
            meta["driver_sample_time_s"] = run.driver_time

    def _jacobian_state(self, refresh_every: int, n_wheels: int) -> tuple:
        """(steps between updates, steps since the last, authority per axle and saturated
        flag per wheel at the last update, torque limit of the references [N m])."""
        from tramdyn.drive.escs import E_TORQUE_LIMIT

        limit = float(self._escs_params[E_TORQUE_LIMIT]) if self.drive.motors else 0.0
        return (
            refresh_every, np.array([refresh_every]), self.axle_authority.copy(),
            np.full(n_wheels, -1.0), limit * (1.0 - 1e-9) if limit > 0.0 else np.inf,
        )

    def jacobian_blocks(self) -> np.ndarray:
        """State indices of the per-axle Jacobian blocks of the ros2 method, padded with −1.

        One block per axle: its coordinates and velocities except the pitch (the pitch of an
        axle is its spin), its wheel spins and the states of its two drives and electric shaft.
        """
        vehicle = self.vehicle
        nb = vehicle.n_bodies
        rows = []
        for a in range(vehicle.n_axles):
            body = int(vehicle.axle_body[a])
            dofs = [k for k in range(6) if k != DOF_PITCH]
            index = [6 * body + k for k in dofs] + [6 * nb + 6 * body + k for k in dofs]
            index += sorted({12 * nb + int(k) for k in vehicle.axle_spin[a]})
            if self.drive.motors:
                layout = self.drive_layout
                for wheel in (2 * a, 2 * a + 1):
                    start = self.index_drive + layout.wheel(wheel)
                    index += list(range(start, start + WHEEL_STATES))
                start = self.index_drive + layout.axle(a)
                index += list(range(start, start + AXLE_STATES))
            rows.append(index)
        width = max(len(r) for r in rows)
        return np.array([r + [-1] * (width - len(r)) for r in rows], dtype=np.int64)

    def _axle_bogie_index(self) -> np.ndarray:
        """Index (0, 1, ... from the front) of the bogie of every axle."""
        bogies = list(self.vehicle.bogie_body)
        return np.array([bogies.index(b) for b in self.vehicle.axle_bogie], dtype=np.int64)

    def _trailing_wheels(self) -> np.ndarray:
        """Left and right wheel of each bogie's trailing (rearmost) axle, for the EDCS."""
        index = self._axle_bogie_index()
        rows = []
        for bogie in range(len(self.vehicle.bogie_body)):
            trailing = int(np.flatnonzero(index == bogie)[-1])
            rows.append((2 * trailing, 2 * trailing + 1))
        return np.array(rows, dtype=np.int64)

    def _edcs_buffers(self, dt: float, n_bogies: int, n_steps: int):
        """The EDCS buffers of a run of ``n_steps`` steps: room for every event it can have
        (one update per step; up to MAX_EVENTS, past which the run reports the loss)."""
        from tramdyn.drive import edcs as edcs_module

        params = (self._edcs_params if self._edcs_params is not None
                  else edcs_module.edcs_parameter_array(dt))
        capacity = min(edcs_module.event_capacity(params, n_bogies, n_steps),
                       edcs_module.MAX_EVENTS)
        return edcs_module.EdcsBuffers.allocate(params, n_bogies, max(capacity, 1),
                                                active=True)
