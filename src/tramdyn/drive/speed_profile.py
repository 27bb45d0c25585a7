"""A driver that follows speed limits and stops: ``drive.speed_profile``.

``{limits: [[s, speed], ...], acceleration, deceleration, jerk, stops: [[s, dwell], ...]}``:
the speed limit [m/s] is piecewise constant from each s [m] on (the first limit also holds
before its s); the leading axle stops at each stop's s for ``dwell`` seconds. s is the route
position (tramdyn.track.route).

Two parts, both numba on plain arrays, run once per time step at the step's start (like the
EDCS logic) and held over the step:

1. **Reference** (:func:`reference_update`): a commanded speed v_c and acceleration a_c, with
   a_c changing by at most ``jerk`` per second and staying within [−deceleration,
   acceleration]. Limits in force: the lowest limit anywhere between the trailing and the
   leading axle (a lower limit holds from when the front reaches it, a higher one from when
   the rear has left the lower section, as tram drivers do). Ahead, every lower limit and the
   next stop are *targets*: the distance :func:`braking_distance` needed to reach the target's
   speed from (v_c, a_c) — jerk down to the deceleration, hold it, jerk back to zero — is
   compared with the distance left, and braking starts when it is no longer shorter. While
   braking the deceleration is built up (or eased off when the distance left is longer than
   needed) at the jerk limit and released so that a_c reaches 0 as v_c reaches the target's
   speed; a stop's target speed is 0, reached at the stop. Between targets v_c follows the
   limit in force (capped by the speed from which each target can still be made,
   :func:`allowed_speed`) with the jerk-limited law a = ±√(2 j |Δv|), which ends at the limit
   without overshoot. At a stop v_c is 0; the dwell counts from when the vehicle is at
   standstill (|V| < ``STANDSTILL``), then the driver leaves for the next target.

2. **Speed controller** (:func:`driver_torque_command`): the torque per wheel
   T = r / n [M_eff a_c + F_res(V)] + K_p (v_c − V) + ∫ K_i (v_c − V) dt, feed-forward of the
   commanded acceleration (M_eff: the vehicle's mass plus its wheels' and rotors' spin
   inertia / r²) and of the running resistance, and a PI on the speed error with closed-loop
   poles at −ω/2 (double; ω = ``bandwidth``): K_p = M_eff ω r / n, K_i = K_p ω / 4. The
   torque is limited to the drive's torque limit (every mode: the same hub motors drive
   the wheels), the integral clamped there (anti-windup). The torque goes to every wheel, as a
   torque program's does: through the ESCS and the drives (``escs``, ``edcs``) or directly
   (``solid``, ``irw``).

The scenario values are checked by :func:`check_limits` and :func:`check_stops`;
:class:`SpeedProfile` holds them and builds the arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

#: Largest speed limit [m/s] (as the scenario's ``speed``).
MAX_SPEED = 40.0
#: Below this |V| [m/s] the vehicle is at standstill: a stop's dwell counts.
STANDSTILL = 0.02
#: Largest lead of the commanded speed over the vehicle's while accelerating [m/s]: beyond it
#: the command waits (its acceleration eases off at the jerk limit), so that a vehicle held
#: back (wheels at their adhesion or the drives' limit, the electric shaft starting from rest)
#: is not followed by a wound-up controller that overshoots the limit afterwards.
LEAD = 0.1

# parameters (float array)
P_ACCELERATION = 0  #: [m/s²]
P_DECELERATION = 1  #: [m/s²]
P_JERK = 2  #: [m/s³]
P_KP = 3  #: [N m per m/s] per wheel
P_KI = 4  #: [N m per m] per wheel
P_MASS = 5  #: effective mass M_eff [kg]
P_RESISTANCE = 6  #: three running-resistance coefficients [N, N s/m, N s²/m²]
P_RADIUS = 9  #: wheel radius [m]
P_WHEELS = 10  #: number of driven wheels
P_FRONT = 11  #: x of the leading axle from the vehicle reference [m]
P_REAR = 12  #: x of the trailing axle [m]
P_TORQUE_LIMIT = 13  #: [N m] per wheel
N_PARAMS = 14

# state (float array)
X_SPEED = 0  #: commanded speed v_c [m/s]
X_ACCELERATION = 1  #: commanded acceleration a_c [m/s²]
X_INTEGRAL = 2  #: integral part of the controller [N m]
X_STOP = 3  #: index of the next stop
X_PHASE = 4  #: PHASE_*
X_TIMER = 5  #: dwell left [s]
X_TORQUE = 6  #: torque command per wheel [N m]
X_LIMIT = 7  #: limit in force [m/s]
X_TARGET_S = 8  #: position of the target braked for [m]
X_TARGET_SPEED = 9  #: its speed [m/s]
N_STATE = 10
#: columns recorded with the results (state indices)
RECORDED = (X_SPEED, X_LIMIT, X_TORQUE, X_PHASE)

PHASE_RUN = 0.0
PHASE_BRAKE = 1.0
PHASE_DWELL = 2.0


@kernel
def _distance(v, a, jerk, duration):
    """Distance [m] covered in ``duration`` from speed v and acceleration a at constant jerk."""
    return duration * (v + duration * (0.5 * a + duration * jerk / 6.0))


@kernel
def braking_distance(v, a, target, deceleration, jerk):
    """Distance [m] to go from speed v [m/s] and acceleration a [m/s²] to the speed ``target``
    with acceleration 0: jerk −j down to −a_p, hold −a_p, jerk +j back to 0, a_p ≤ deceleration.

    0 when v ≤ target and a ≤ 0. When a < 0 already brakes more than needed (easing off at once
    ends below the target), the distance of easing off at once.
    """
    if v <= target and a <= 0.0:
        return 0.0
    peak_squared = jerk * (v - target) + 0.5 * a * a
    if a < 0.0 and peak_squared < a * a:
        t = -a / jerk
        return _distance(v, a, jerk, t)
    peak = math.sqrt(max(peak_squared, 0.0))
    hold = 0.0
    if peak > deceleration:
        peak = deceleration
        hold = (v - target + 0.5 * a * a / jerk - peak * peak / jerk) / peak
    t1 = (a + peak) / jerk
    d1 = _distance(v, a, -jerk, t1)
    v1 = v + a * t1 - 0.5 * jerk * t1 * t1
    d2 = hold * (v1 - 0.5 * peak * hold)
    v2 = v1 - peak * hold
    t3 = peak / jerk
    return d1 + d2 + _distance(v2, -peak, jerk, t3)


@kernel
def allowed_speed(distance, target, deceleration, jerk):
    """Highest speed [m/s] from which, at zero acceleration, ``target`` can be reached within
    ``distance`` [m] (:func:`braking_distance`); ``target`` at distance ≤ 0."""
    if distance <= 0.0:
        return target
    low = target
    high = target + math.sqrt(2.0 * deceleration * distance) + deceleration * deceleration / jerk
    for _ in range(60):
        middle = 0.5 * (low + high)
        if braking_distance(middle, 0.0, target, deceleration, jerk) <= distance:
            low = middle
        else:
            high = middle
    return low


@kernel
def _section(s, limit_s):
    """Index of the limit in force at s (the first one before its s)."""
    i = 0
    for k in range(limit_s.size):
        if limit_s[k] <= s:
            i = k
    return i


@kernel
def limit_in_force(rear, front, limit_s, limit_v):
    """Lowest speed limit [m/s] between the trailing (rear) and the leading axle (front)."""
    lowest = limit_v[_section(rear, limit_s)]
    for k in range(limit_s.size):
        if rear < limit_s[k] <= front and limit_v[k] < lowest:
            lowest = limit_v[k]
    return lowest


@kernel
def reference_update(t, dt, s_vehicle, V, params, limit_s, limit_v, stop_s, stop_dwell, state,
                     stop_times):
    """Advance the commanded speed and acceleration (``state``) over one step of dt [s].

    ``s_vehicle`` [m] is the vehicle reference's route position, V [m/s] its speed.
    ``stop_times`` (stops × 2) receives each stop's arrival and departure time [s].
    """
    front = s_vehicle + params[P_FRONT]
    rear = s_vehicle + params[P_REAR]
    a_max = params[P_ACCELERATION]
    b_max = params[P_DECELERATION]
    jerk = params[P_JERK]
    step = jerk * dt
    v = state[X_SPEED]
    a = state[X_ACCELERATION]
    k = int(state[X_STOP])
    force = limit_in_force(rear, front, limit_s, limit_v)
    state[X_LIMIT] = force
    if state[X_PHASE] == PHASE_DWELL:
        state[X_SPEED] = 0.0
        state[X_ACCELERATION] = 0.0
        if abs(V) < STANDSTILL or state[X_TIMER] < stop_dwell[k]:
            if state[X_TIMER] == stop_dwell[k]:
                stop_times[k, 0] = t  # arrival: the vehicle has come to rest
            state[X_TIMER] -= dt
        if state[X_TIMER] <= 0.0:
            stop_times[k, 1] = t
            state[X_STOP] = k + 1
            state[X_PHASE] = PHASE_RUN
        return
    # the most pressing target ahead: the smallest distance left over the braking distance
    margin = 1e300
    target_s = 0.0
    target_v = 0.0
    cruise = force
    reach = braking_distance(v, a, 0.0, b_max, jerk) + v * dt + 1.0
    for i in range(limit_s.size):
        d = limit_s[i] - front
        if d <= 0.0 or limit_v[i] >= force:
            continue  # behind the leading axle, or no lower than the limit in force
        if d > reach:
            break
        if limit_v[i] < v:  # a target to brake for
            spare = d - braking_distance(v, a, limit_v[i], b_max, jerk)
            if spare < margin:
                margin = spare
                target_s = limit_s[i]
                target_v = limit_v[i]
        # never faster than the speed from which it can still be reached
        cruise = min(cruise, allowed_speed(d, limit_v[i], b_max, jerk))
    stopping = False
    if k < stop_s.size:
        d = stop_s[k] - front
        if d <= reach:
            spare = d - braking_distance(v, a, 0.0, b_max, jerk)
            if spare <= margin:
                margin = spare
                target_s = stop_s[k]
                target_v = 0.0
                stopping = True
            cruise = min(cruise, allowed_speed(d, 0.0, b_max, jerk))
    braking = state[X_PHASE] == PHASE_BRAKE
    if braking and (target_s != state[X_TARGET_S] or target_v != state[X_TARGET_SPEED]):
        # the target braked for is passed or another one is more pressing: decide again
        braking = margin <= v * dt
    if not braking and margin <= v * dt:
        braking = True
    if braking:
        state[X_PHASE] = PHASE_BRAKE
        state[X_TARGET_S] = target_s
        state[X_TARGET_SPEED] = target_v
        a_before = a
        if v - target_v <= 0.5 * a * a / jerk and a < 0.0:
            a = min(0.0, a + step)  # release: a reaches 0 as v reaches the target speed
        elif margin <= v * dt:
            a = max(-b_max, a - step)  # not enough distance left: brake harder
        else:
            a = min(0.0, a + step)  # more distance left than needed: ease off
        v = v + 0.5 * (a_before + a) * dt  # exact for the acceleration's linear pieces
        if v <= 0.0:
            a = 0.0  # at rest (the release ends here to within a step's jerk)
        if v <= target_v + 1e-9 and a >= -step:
            v = max(target_v, 0.0)
            a = 0.0
            state[X_PHASE] = PHASE_RUN
            if stopping and target_v == 0.0:
                state[X_PHASE] = PHASE_DWELL
                state[X_TIMER] = stop_dwell[k]
        state[X_SPEED] = max(v, 0.0)
        state[X_ACCELERATION] = a
        return
    state[X_PHASE] = PHASE_RUN
    error = cruise - v
    wanted = math.sqrt(2.0 * jerk * abs(error))
    wanted = min(wanted, a_max) if error >= 0.0 else -min(wanted, b_max)
    if v - V > LEAD and wanted > 0.0:
        wanted = 0.0  # the vehicle lags: wait for it
    a_new = a + min(max(wanted - a, -step), step)
    state[X_SPEED] = max(v + 0.5 * (a + a_new) * dt, 0.0)
    a = a_new
    state[X_ACCELERATION] = a


@kernel(entry=True)
def driver_torque_command(dt, V, params, state):
    """Torque per wheel [N m] of the speed controller for the commanded speed and acceleration
    of ``state`` at the vehicle speed V [m/s]; updates the integral part."""
    n = params[P_WHEELS]
    radius = params[P_RADIUS]
    moving = min(abs(V) / 0.1, 1.0) * (1.0 if V >= 0.0 else -1.0)  # no static resistance at rest
    resistance = (params[P_RESISTANCE] * moving + params[P_RESISTANCE + 1] * V
                  + params[P_RESISTANCE + 2] * V * abs(V))
    feed_forward = radius / n * (params[P_MASS] * state[X_ACCELERATION] + resistance)
    error = state[X_SPEED] - V
    limit = params[P_TORQUE_LIMIT]
    integral = state[X_INTEGRAL] + params[P_KI] * error * dt
    integral = min(max(integral, -limit), limit)
    state[X_INTEGRAL] = integral
    torque = feed_forward + params[P_KP] * error + integral
    torque = min(max(torque, -limit), limit)
    state[X_TORQUE] = torque
    return torque


@kernel
def standing(state, stop_dwell):
    """1.0 while the driver stands at a stop with the vehicle at rest (its dwell counting),
    else 0.0.

    The engine then holds the vehicle's state with every velocity zero (brakes applied, nothing
    moves) instead of integrating it: at rest the regularised creep law (creepages over
    max(|V|, 0.01 m/s)) is a stiff Coulomb friction under which wheels that are free to spin
    kept sliding at saturated creep forces (module A, irw, 20 s dwells: about 240 W each, 5 %
    of the line's frictional energy), which a standing tram does not do.
    """
    if state[X_PHASE] != PHASE_DWELL:
        return 0.0
    k = int(state[X_STOP])
    return 1.0 if state[X_TIMER] < stop_dwell[k] else 0.0


@kernel
def speed_profile_step(t, dt, s_vehicle, V, params, limit_s, limit_v, stop_s, stop_dwell, state,
                       stop_times):
    """One step of the driver: reference, then the torque per wheel [N m] (also in state)."""
    reference_update(t, dt, s_vehicle, V, params, limit_s, limit_v, stop_s, stop_dwell, state,
                     stop_times)
    return driver_torque_command(dt, V, params, state)


# -- input ---------------------------------------------------------------------------------


def _pairs(value: Any, key: str, what: str) -> list[tuple[float, float]]:
    if isinstance(value, str | bytes) or not isinstance(value, Sequence):
        raise InputError(key, value, f"a list of [{what}] pairs")
    pairs = []
    for i, item in enumerate(value):
        if isinstance(item, str | bytes) or not isinstance(item, Sequence) or len(item) != 2:
            raise InputError(f"{key}[{i}]", item, f"[{what}]")
        numbers = []
        for j, part in enumerate(item):
            name = what.split(", ")[j]
            if isinstance(part, bool) or not isinstance(part, int | float):
                raise InputError(f"{key}[{i}] {name}", part, "a number")
            if not math.isfinite(float(part)):
                raise InputError(f"{key}[{i}] {name}", part, "a finite number")
            numbers.append(float(part))
        pairs.append((numbers[0], numbers[1]))
    return pairs


def _increasing(pairs: list[tuple[float, float]], key: str) -> None:
    for i in range(1, len(pairs)):
        if not pairs[i][0] > pairs[i - 1][0]:
            raise InputError(f"{key}[{i}] s", pairs[i][0],
                             f"larger than the s before ({pairs[i - 1][0]:g} m): s increasing")


def check_limits(value: Any, key: str = "drive.speed_profile.limits") -> list[list[float]]:
    """``[[s, speed], ...]``: s strictly increasing [m], 0 < speed <= 40 m/s."""
    pairs = _pairs(value, key, "s, speed")
    if not pairs:
        raise InputError(key, value, "at least one [s, speed]")
    _increasing(pairs, key)
    for i, (_, speed) in enumerate(pairs):
        if not 0.0 < speed <= MAX_SPEED:
            raise InputError(f"{key}[{i}] speed", speed, f"a speed limit in m/s, > 0 and <= "
                             f"{MAX_SPEED:g}")
    return [list(p) for p in pairs]


def check_stops(value: Any, key: str = "drive.speed_profile.stops") -> list[list[float]]:
    """``[[s, dwell], ...]``: s strictly increasing [m], 0 <= dwell <= 3600 s."""
    if value is None:
        return []
    pairs = _pairs(value, key, "s, dwell")
    _increasing(pairs, key)
    for i, (_, dwell) in enumerate(pairs):
        if not 0.0 <= dwell <= 3600.0:
            raise InputError(f"{key}[{i}] dwell", dwell, "a time in s, 0 ... 3600")
    return [list(p) for p in pairs]


@dataclass(frozen=True)
class SpeedProfile:
    """A checked speed profile (``drive.speed_profile``)."""

    limits: tuple[tuple[float, float], ...]
    acceleration: float = 1.0
    deceleration: float = 1.2
    jerk: float = 1.0
    stops: tuple[tuple[float, float], ...] = field(default_factory=tuple)
    bandwidth: float = 1.0
    #: [s] the driver's sample period with the error-controlled integrator (fixed steps: every
    #: step). Assumption: 0.5 ms, the fixed step the engine ran the driver at before (0.42-0.5
    #: ms on the line preset), so that its discrete decisions keep that resolution: at 1 ms the
    #: release of the braking command at a stop ended with 0.036 m/s^2 left (0.03 at 0.5 ms,
    #: tests/drive/test_speed_profile_engine.py); it divides every output interval up to 2 kHz,
    #: so the recorded command is sampled evenly
    sample_time: float = 5e-4

    @classmethod
    def from_spec(cls, spec: Any) -> SpeedProfile:
        """From the scenario's ``drive.speed_profile`` (a mapping or its pydantic model)."""
        data = spec.model_dump() if hasattr(spec, "model_dump") else dict(spec)
        limits = check_limits(data["limits"])
        stops = check_stops(data.get("stops", []))
        values = {}
        for name in ("acceleration", "deceleration", "jerk", "bandwidth", "sample_time"):
            if name in data:
                number = data[name]
                if isinstance(number, bool) or not isinstance(number, int | float) or not (
                    math.isfinite(number) and number > 0.0
                ):
                    raise InputError(f"drive.speed_profile.{name}", number, "a number > 0")
                values[name] = float(number)
        return cls(tuple(map(tuple, limits)), stops=tuple(map(tuple, stops)), **values)

    @property
    def lowest_limit(self) -> float:
        return min(v for _, v in self.limits)

    @property
    def highest_limit(self) -> float:
        return max(v for _, v in self.limits)

    def arrays(
        self,
        mass: float,
        radius: float,
        wheels: int,
        front: float,
        rear: float,
        torque_limit: float,
        resistance: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> tuple[np.ndarray, ...]:
        """(params, limit_s, limit_v, stop_s, stop_dwell) for the kernels.

        ``mass``: effective mass [kg] (vehicle mass + spin inertia / r²); ``radius`` [m];
        ``wheels``: number of wheels the torque acts on; ``front``/``rear``: x of the leading /
        trailing axle from the vehicle reference [m]; ``torque_limit`` [N m] per wheel;
        ``resistance``: running-resistance coefficients [N, N s/m, N s²/m²].
        """
        params = np.zeros(N_PARAMS)
        params[P_ACCELERATION] = self.acceleration
        params[P_DECELERATION] = self.deceleration
        params[P_JERK] = self.jerk
        kp = mass * self.bandwidth * radius / wheels
        params[P_KP] = kp
        params[P_KI] = kp * self.bandwidth / 4.0
        params[P_MASS] = mass
        params[P_RESISTANCE : P_RESISTANCE + 3] = resistance
        params[P_RADIUS] = radius
        params[P_WHEELS] = wheels
        params[P_FRONT] = front
        params[P_REAR] = rear
        params[P_TORQUE_LIMIT] = torque_limit
        limits = np.array(self.limits, dtype=float).reshape(-1, 2)
        stops = np.array(self.stops, dtype=float).reshape(-1, 2)
        return (
            params, np.ascontiguousarray(limits[:, 0]), np.ascontiguousarray(limits[:, 1]),
            np.ascontiguousarray(stops[:, 0]), np.ascontiguousarray(stops[:, 1]),
        )

    def initial_state(self, speed: float, s_front: float) -> np.ndarray:
        """Driver state at t = 0: commanded speed = the vehicle's, no acceleration, the first
        stop ahead of the leading axle next."""
        state = np.zeros(N_STATE)
        state[X_SPEED] = speed
        state[X_STOP] = sum(1 for s, _ in self.stops if s < s_front)
        state[X_TARGET_S] = math.nan
        return state


#: Lateral acceleration not compensated by cant [m/s²] of :func:`limits_for_route`: the upper
#: of the paper's two curving cases (0.5 and 0.8 m/s², Barbera et al. 2014, sections 2 and
#: 4.3), inside the 0.65–1.0 m/s² that tram alignment guides are said to allow (assumed: no
#: guide's text could be consulted here).
LATERAL_ACCELERATION = 0.8
#: Curvature below which the track counts as straight for :func:`limits_for_route` [1/m].
STRAIGHT_CURVATURE = 1.0 / 20000.0


def limits_for_route(
    route: Any,
    line_speed: float,
    lateral_acceleration: float = LATERAL_ACCELERATION,
    rounding: float = 5.0 / 3.6,
    step: float = 0.5,
    shortest: float = 20.0,
) -> list[list[float]]:
    """Speed limits ``[[s, speed], ...]`` of a route by its radii: over every curved stretch
    (from where the curvature starts to where it ends, transitions included) the speed at
    which the lateral acceleration not compensated by the cant, V² |κ| − g h / TRACK_BASE,
    equals ``lateral_acceleration`` at the stretch's tightest point (h the superelevation),
    rounded down to a multiple of ``rounding`` (default 5 km/h) and at most ``line_speed``;
    ``line_speed`` [m/s] elsewhere. A stretch of a higher limit shorter than ``shortest`` [m]
    between two lower ones (the tangent of an S-curve) takes the higher of the two: no sign
    would allow a speed for a few metres. ``route``: a :class:`tramdyn.track.route.Route`.
    """

    profile = route.profile(step)
    s, curvature, cant = profile["s"], np.abs(profile["curvature"]), np.abs(profile["cant"])
    gravity = 9.80665
    curved = curvature > STRAIGHT_CURVATURE
    # g h / TRACK_BASE with h = TRACK_BASE sin(cant): g sin(cant)
    compensated = lateral_acceleration + gravity * np.sin(cant)
    with np.errstate(divide="ignore"):
        local = np.where(curved, np.sqrt(compensated / np.maximum(curvature, 1e-300)), np.inf)
    limits: list[list[float]] = [[float(s[0]), float(line_speed)]]
    i = 0
    while i < s.size:
        if not curved[i]:
            i += 1
            continue
        j = i
        while j + 1 < s.size and curved[j + 1]:
            j += 1
        speed = float(np.min(local[i : j + 1]))
        speed = min(line_speed, math.floor(speed / rounding + 1e-9) * rounding)
        # from the last straight point before the stretch to the first after it, whole metres
        start = math.floor(float(s[max(i - 1, 0)]) + 1e-9)
        end = math.ceil(float(s[min(j + 1, s.size - 1)]) - 1e-9)
        if speed < line_speed:
            if limits[-1][0] >= start - 1e-9:
                limits[-1][1] = min(limits[-1][1], speed)
            else:
                limits.append([start, speed])
            limits.append([end, float(line_speed)])
        i = j + 1
    for k in range(1, len(limits) - 1):
        length = limits[k + 1][0] - limits[k][0]
        lower = max(limits[k - 1][1], limits[k + 1][1])
        if length < shortest and limits[k][1] > lower:
            limits[k][1] = lower
    # adjacent sections of the same speed are one
    merged = [limits[0]]
    for item in limits[1:]:
        if abs(item[1] - merged[-1][1]) < 1e-12:
            continue
        merged.append(item)
    return merged
