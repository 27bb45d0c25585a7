"""Error-controlled time stepping with Rosenbrock-W methods (``ros2-adaptive``, default, and
``ros34pw2-adaptive``).

Methods. Both are W-methods, of their order for *any* matrix W, which is what our W is:
block-diagonal (the axle blocks and the speed column of :mod:`tramdyn.sim.integrate`, and the
column of the vehicle position, below), zero in every other row, and stale between updates. The
error estimate is the difference from an embedded solution that is a W-method too:

- ROS2 (Verwer, Spee, Blom and Hundsdorfer, SIAM J. Sci. Comput. 20, 1999, 1456-1480), order
  2, with the estimate of that paper: ŷ = y_n + h k_1, the linearly implicit Euler step inside
  ROS2 (order 1). The step-size exponent is 1/2.
- ROS34PW2 (Rang and Angermann, BIT Numer. Math. 45, 2005, 761-787), 4 stages, order 3,
  stiffly accurate, with the embedded order-2 solution b̂ of that paper (the coefficients
  cross-checked against two independent implementations). Exponent 1/3.

``tests/sim/test_adaptive.py`` measures both orders and both embedded orders on a nonlinear
problem with a deliberately wrong W.

Why ROS2 is the default. At equal accuracy on ``edcs`` the two cost about the same, but on
irregular tangent track with IRWs ROS34PW2's estimate missed a bias of its own: +28 % in B1's
frictional energy at its default tolerances (+13 % with the axles' vertical velocities ten
times tighter), where ROS2's pessimistic order-1 estimate keeps the error within 1 %
(docs/performance.md).

W's position column (``solver.position_column``, on by default). The forces depend on the
vehicle position s: the rails (irregularity, layout) move under the wheels, by (∂f/∂s)·V per
second. W holds that column in the axle blocks' rows (s's own row stays zero, so it is a
coupling column like the speed's, applied in :func:`tramdyn.sim.integrate.solve_blocks`
without entering the factorisation), renewed with the Jacobian and, alone (one right-hand side,
no factorisation), after every step landing on a position stop, where the rails' slopes step.
Without it ROS2's order-1 estimate on irregular track is dominated by the missing term, about
ten times the error it is meant to measure (``bench/probe_w_position.py``: J f against W f).
The rails' slopes change along s, so the column is renewed every ``position_interval`` (2 ms)
as well (:data:`CONTROLLER`).
With it, against rk4 at 1/24 ms (``bench/bench_tolerance_groups.py``, the default against
``--set solver.position_column=false``; docs/model.md, "Integration"), the right-hand sides per
simulated second fall 1.7x (tram35 ``edcs``), 2.0x (module-a) and 2.4x (IRW tangent, seeds
1-10) at the same targets. Renewed with the Jacobian only (``position_refresh`` 0) it saves
half as much (IRW tangent seed 1: 7,984 right-hand sides per second against 4,077 and 10,315
without the column). More steps are rejected (tram35 ``edcs`` 1.1 % → 7.7 % of the
attempts, the IRW tangent 0.2-0.4 % → 7.5-16 %): the estimate now follows the true local
error, which varies from step to step (grid points, flange contact), where before the smooth
missing term set a smaller, steady step; see :data:`CONTROLLER` for what was measured
against it.

W and the step size. A step h may use the matrices factorised at h_f: (I − γ h_f J) is
(I − γ h W) with W = (h_f/h) J, a valid W. The controller's settings (:data:`CONTROLLER`) say
when that is used; in short every change of the step re-factorises (Gauss-Jordan, 26 µs on
tram35, about two right-hand sides: ``bench/profile_adaptive.py``), steps shortened to a stop
excepted, and an accepted step is never followed by a shorter one (the step shrinks on
rejections only).

Error norm: max (or, selectable, RMS) over the states of |est| / (atol + rtol · max(|y_n|,
|y_n+1|)), ``est`` the estimate filtered through (I − γ h_f W)⁻¹, atol and rtol per state group
(:meth:`tramdyn.sim.simulation.Simulation.tolerance_arrays`); the frictional energies are left
out (they integrate the other states). A step with norm ≤ 1 is accepted; non-finite states are
a rejection (a diverging step is retried smaller; below ``min_step`` the run stops, failed).

Stops. A step never passes a *stop*; it is shortened to end on it:

- the end of the run;
- discontinuities of the right-hand side: the vehicle positions at which any body's track frame
  passes a segment boundary of the layout (curvature steps of curves without transition, ends of
  clothoids and cant ramps) and the edges of position-based torque-program windows; the edges
  of time-based windows (the irregularity's rails are a C2 cubic spline: no stops there). A
  step ends a hair (``MARGIN``) before such a stop, and the next starts a hair after it, so
  that no stage of either step evaluates the right-hand side on the wrong side (the last stage
  sits at the step's end);
- EDCS sample instants, see below.

Records at the output rate are at exact output times, by dense output (the cubic Hermite
interpolant of the step, from the states and derivatives at both ends, and the right-hand side
there for the forces): the trajectory does not depend on the output rate.

EDCS. With variable steps the EDCS is a sampled controller with its own period T_c (the drive
parameter ``edcs.sample_time``, 0.5 ms: the former fixed step): at every sample instant in an
accepted step (t, t + h] its logic runs on the reference torques and wheel speeds interpolated
linearly between the step's ends, in time order, and its authority holds until the next sample
(zero-order hold). A switching event is thus placed on the same sample grid as with the fixed
0.5 ms step. The authority must not change inside a step: while a bogie's authority ramps
(switching off or on) steps end on every sample; and when a sample inside a step moves the
authority (an instant switch, or the first sample of a ramp that started inside the step), the
EDCS is restored to the step's start and the step redone to end on that sample
(``C_EDCS_REDOS``).

Driver. The speed-profile driver (:mod:`tramdyn.drive.speed_profile`) is a sampled controller
too, every ``speed_profile.sample_time`` (0.5 ms): its torque is held between samples, so every
sample is a stop (steps end on it), and the driver runs at the step's end on that state, as the
fixed-step engine runs it at a step's start. While it stands at a stop the state is held (its
velocities set to zero once), from sample to sample, with the records and EDCS samples of that
state. A record at a step's end is taken after the EDCS and the driver have sampled there.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.drive.edcs import (
    MODE_TURNING_OFF,
    MODE_TURNING_ON,
    S_AUTHORITY,
    S_HEAD,
    S_MODE,
    edcs_update,
)
from tramdyn.drive.speed_profile import speed_profile_step, standing
from tramdyn.drive.torque_program import A_BASE
from tramdyn.kernel import kernel
from tramdyn.sim.integrate import (
    C_ACCEPTED,
    C_EDCS_REDOS,
    C_LANDINGS,
    C_REJECTED,
    C_RHS,
    compute_jacobian,
    derailed,
    drive_loops_changed,
    factor_blocks,
    note_drive_loops,
    position_column,
    record,
    rosenbrock_stages,
    solve_blocks,
)
from tramdyn.sim.rhs import rhs

#: the embedded weights b̂ of ROS34PW2 (Rang and Angermann 2005), in the α/Γ form
ROS34PW2_EMBEDDED = (
    3.7810903145819369e-01, -9.6042292212423178e-02, 0.5, 2.1793326075422950e-01,
)
#: Step-size controller (copied into the settings array of every run):
#: - the factorised matrices (I − γ h_f W) are kept while refactor_down · h_f ≤ h ≤
#:   refactor_up · h_f, i.e. a step h uses W = (h_f / h) J; ROS2 is stable only for h ≤ 1.13 h_f
#:   and damps stiff components less and less as h falls below h_f (R(−∞) = 0.39 at h = h_f /
#:   1.1, 0.96 at h_f / 1.5: :func:`w_scale_stability`), and with W off the Jacobian by a factor
#:   of 2.6 the stiff wheel-spin components of the ROS34PW2 error estimate grew a thousandfold
#:   (module-a, ``edcs``), so every change of the step re-factorises (refactor_up and _down at
#:   1 ± 1e-4) except for steps shortened to end on a stop;
#: - an increase of the step below ``hold_growth`` is not taken (keeps the factorisation);
#: - nor is a decrease after an accepted step by a factor of ``hold_shrink`` or more: at 0.9,
#:   the safety factor, that is every decrease after an accepted step (its norm ≤ 1 gives a
#:   factor ≥ 0.9), so the step shrinks only on a rejection. Half the re-factorisations were
#:   such decreases (by < 10 %); measured against 1 (off; bench/bench_tolerance_groups.py,
#:   labels ``default`` and ``hold-shrink-0.9``): factorisations per simulated second 545 → 233
#:   on tram35 ``edcs`` (26 µs each: 3.5 % of the stepping), right-hand sides 2 % fewer,
#:   rejections 585 → 926; frictional energies within 0.035 % (``edcs``) and 0.52 % (IRW
#:   tangent, seeds 1-10; 0.72 % before), B1's peaks within 1.9 %;
#: - the error estimate is filtered through (I − γ h_f W)⁻¹ (``filter_error``): ROS2's
#:   embedded Euler step has R̂(−∞) = 1 − 1/γ = −2.4, so unfiltered its estimate of a stiff
#:   component is larger than that component itself (Hairer and Wanner, Solving ODEs II,
#:   section IV.8, filter the estimate of RADAU5 in the same way);
#: - ``rejections_renew`` rejections in a row renew the Jacobian (a stale W is then suspected);
#: - the next step is h · clip(safety · norm^(−1/(q+1)), shrink_min, growth_max)
#:   (:func:`_accepted_factor`; ``pi_current`` 1 and ``pi_previous`` 0: the classical
#:   controller). Gustafsson's PI controller (0.7, 0.4) took 1.8x the steps on tram35 ``edcs``
#:   (its steady norm is safety^(1/0.15) = 0.50, not 0.81) and still 1.4x with the safety
#:   raised to 0.969 for the same steady norm: the steps are set by accuracy, not by
#:   stability (0.7 % rejected), which is what PI control is for;
#: - ``norm`` 0: the max norm (:func:`_error_norm`), so that a flange impact on one wheel is
#:   not averaged away by the other states. The RMS norm (1) with the same tolerances took
#:   2.8x fewer right-hand sides on tram35 ``edcs`` but missed every target (B1 peak 6.2 %,
#:   IRW tangent energy 12.5 %); with every tolerance divided by 6 (≈ √(N/n), the RMS of n
#:   equal ratios among N states, n the axles: N/n ≈ 41 on both vehicles) it holds them
#:   (energy 0.055 %, B1 peak 1.67 %, IRW tangent 1.21 % on seeds 1-10) at 1.26x (tram35),
#:   1.03x (module-a) and 1.29x (tangent) fewer right-hand sides, spending most of the peak
#:   and IRW margins: kept selectable, not the default (docs/performance.md);
#: - with W's position column the rejections rise (tram35 ``edcs`` 926 → 3,747 in 15 s,
#:   IRW tangent seed 1 116 → 2,295 in 10 s, 12 % of the attempts), for two reasons
#:   (``python bench/probe_rejections.py --cases t1,tram35``): the step after one landing on a
#:   position stop carries the proposal of the steps before into the slope step's aftermath
#:   (the rail's lateral velocity V · slope steps there, so the forces do), and 41 % of those
#:   steps are rejected on the tangent (35 % of its rejections; 4 % without the column); and
#:   the norm of the free steps varies from step to step (5-95 % of the ratio of consecutive
#:   norms at an equal step 0.60-1.44, against 0.98-1.01 without the column, whose missing term
#:   was smooth), so the step, shrinking on rejections only, finds its limit by them. Measured
#:   against (cost: right-hand sides + 2 factorisations per simulated second, tangent seeds 1-3
#:   and tram35 ``edcs``): ``position_landing_factor`` 0.7 on the step after a position landing
#:   (seed 1: rejections −35 %, cost +3 %; 0.5: −46 %, +17 %), ``hold_shrink`` 1 (rejections
#:   −7 to −22 %, cost +13 to +16 %), the PI controller (rejections ÷11 to ÷27, cost +22 to
#:   +29 %): none pays, a rejection costing
#:   about one right-hand side and one or two factorisations (bench/results/w_position_column.json);
#: - ``position_refresh`` 0 renews the position column with the Jacobian only (measured: above);
#: - ``position_interval``: the column is renewed (one right-hand side) at least this often [s].
#:   The rails are a cubic spline (:mod:`tramdyn.track.irregularity`), so their slopes, and
#:   the column, change all along s, where the straight pieces before kept them between the
#:   grid points the steps landed on. Measured (``bench/probe_w_position.py`` does the same
#:   with the old rails; right-hand sides in 15 s ``edcs`` tram35 / module-a, 10 s IRW tangent
#:   seed 1, against rk4 at 1/24 ms): with the Jacobian only (every 0.1 s) 115,291 / 87,843 /
#:   71,902, every step 117,080 / 68,662 / 43,530, every 2 ms 89,349 / 56,479 / 35,350, and
#:   every 1 ms no fewer (seeds 2, 3: 36,014, 40,577 against 33,440, 37,432); energies within
#:   the same 0.07 % (``edcs``) and 0.4-2.0 % (seeds 1-3, the spread of the IRW tangent's own
#:   sensitivity: seed 3's B1 -1.7, -1.8 and -2.0 % at 2, 1 and 0 ms).
CONTROLLER = {
    "refactor_up": 1.0001,
    "refactor_down": 0.9999,
    "filter_error": 1.0,
    "rejections_renew": 3.0,
    "safety": 0.9,
    "shrink_min": 0.2,
    "growth_max": 2.0,
    "hold_growth": 1.2,
    "norm": 0.0,
    "pi_current": 1.0,
    "pi_previous": 0.0,
    "hold_shrink": 0.9,
    "position_landing_factor": 1.0,
    "position_refresh": 1.0,
    "position_interval": 0.002,
}
#: a step ends this far before a discontinuity and the next starts this far after it [s]
MARGIN = 1e-9
#: time comparisons (record instants, samples, stops) [s]
TIME_EPS = 1e-12

# status codes beyond those of the right-hand side (0 ok, 1 NaN, 2 lateral range, 3 Y/Q)
STATUS_STEP_TOO_SMALL = 4
STATUS_RECORDS_FULL = 5  #: internal: the record rows given were too few

# control array (persists between chunks)
A_STEP = 0  #: proposed next step [s]
A_FACTOR_STEP = 1  #: step h_f of the factorised matrices [s] (0: none yet)
A_JACOBIAN_TIME = 2  #: time of the last Jacobian [s]
A_MIN_STEP = 3  #: smallest accepted step [s]
A_MAX_STEP = 4  #: largest accepted step [s]
A_REJECT_STREAK = 5  #: rejections in a row
A_FORCE_JACOBIAN = 6  #: 1: renew the Jacobian before the next attempt
A_EDCS_STOP = 7  #: an EDCS sample the next step must end on [s] (−1: none)
A_MIN_FREE_STEP = 8  #: smallest accepted step that was not shortened to a stop [s]
A_DRIVER_NEXT = 9  #: index k of the speed-profile driver's next sample, at k · P_DRIVER_TIME
A_HELD_TIME = 10  #: time the state was held standing at stops [s]
A_PREVIOUS_NORM = 11  #: error norm of the last accepted step (0: none yet)
A_POSITION_TIME = 12  #: time W's position column was last renewed [s]
N_CONTROL = 13

# settings array (read only)
P_MAX_STEP = 0  #: [s]
P_MIN_STEP = 1  #: a rejected step below this stops the run [s]
P_JACOBIAN_INTERVAL = 2  #: longest time between Jacobian updates [s]
P_RECORD_INTERVAL = 3  #: 1 / output rate [s]
P_SAMPLE_TIME = 4  #: EDCS sample period [s]
P_REFACTOR_UP = 5
P_REFACTOR_DOWN = 6
P_FILTER_ERROR = 7
P_REJECTIONS_RENEW = 8
P_SAFETY = 9
P_SHRINK_MIN = 10
P_GROWTH_MAX = 11
P_HOLD_GROWTH = 12
P_DRIVER_TIME = 13  #: sample period of the speed-profile driver [s]
P_NORM = 14  #: 0: max norm, 1: root mean square over the states in the norm
P_PI_CURRENT = 15  #: controller exponent on the step's norm, times 1 / (q + 1)
P_PI_PREVIOUS = 16  #: controller exponent on the previous accepted step's norm, times 1 / (q + 1)
P_HOLD_SHRINK = 17
P_POSITION_LANDING_FACTOR = 18  #: the proposal after a step landing on a position stop, times
P_POSITION_REFRESH = 19  #: 1: W's position column (if on) anew after a position stop
P_POSITION_INTERVAL = 20  #: longest time between renewals of W's position column [s]
N_SETTINGS = 21
CONTROLLER_SLOTS = {
    "refactor_up": P_REFACTOR_UP, "refactor_down": P_REFACTOR_DOWN,
    "filter_error": P_FILTER_ERROR, "rejections_renew": P_REJECTIONS_RENEW,
    "safety": P_SAFETY, "shrink_min": P_SHRINK_MIN, "growth_max": P_GROWTH_MAX,
    "hold_growth": P_HOLD_GROWTH, "norm": P_NORM, "pi_current": P_PI_CURRENT,
    "pi_previous": P_PI_PREVIOUS, "hold_shrink": P_HOLD_SHRINK,
    "position_landing_factor": P_POSITION_LANDING_FACTOR,
    "position_refresh": P_POSITION_REFRESH,
    "position_interval": P_POSITION_INTERVAL,
}

# columns of the optional step log (one row per attempt, while it has room)
L_TIME = 0  #: start of the step [s]
L_STEP = 1  #: its size [s]
L_NORM = 2  #: error norm
L_OUTCOME = 3  #: 0 accepted, 1 rejected, 2 redone for an EDCS sample
L_JACOBIAN = 4  #: 1: the Jacobian was renewed before it, 2: the matrices re-factorised
L_STOP = 5  #: 1: shortened to end on a stop (kind + 1 of the stop), 0: not
L_WORST = 6  #: index of the state with the largest error ratio
N_LOG = 7

# stop kinds
STOP_EXACT = 0  #: the end of the run, an EDCS or driver sample: end exactly there
STOP_POSITION = 1  #: a discontinuity in the vehicle position
STOP_TIME = 2  #: a discontinuity in time


def embedded_tableau(name: str = "ros34pw2") -> tuple:
    """(a, C, m, e, stage time fractions, γ, q) of an embedded Rosenbrock-W pair in transformed
    variables: y_{n+1} = y_n + Σ m_j u_j, error estimate Σ e_j u_j = y_{n+1} − ŷ_{n+1}, q the
    order of ŷ (the step-size exponent is 1 / (q + 1)).

    - ``ros34pw2``: b̂ of Rang and Angermann (2005), order 2 (a W-method too);
    - ``ros2``: ŷ = y_n + h k_1, the linearly implicit Euler step inside ROS2, order 1 for any
      W, the estimate of Verwer et al. (1999).
    """
    from tramdyn.sim.integrate import ros34pw2_gamma, rosenbrock_tableau

    a, c, m, stage_time, gamma = rosenbrock_tableau(name)
    if name == "ros2":
        m_hat = np.array([1.0 / gamma, 0.0])
        return a, c, m, m - m_hat, stage_time, gamma, 1
    if name != "ros34pw2":
        raise ValueError(f"no embedded solution for {name!r}")
    m_hat = np.array(ROS34PW2_EMBEDDED) @ np.linalg.inv(ros34pw2_gamma())
    return a, c, m, m - m_hat, stage_time, gamma, 2


def w_scale_stability(scale: float, tableau=None, points: int = 300) -> float:
    """Largest |R(z)| of the method on y' = λ y with W = scale · λ, over a sector of the left
    half plane (|Im z| ≤ 10 |Re z|, |z| from 1e-2 to 1e7): ≤ 1 means stable there."""
    a, c, m, _, _, gamma, _ = tableau or embedded_tableau()
    worst = 0.0
    for x in -np.logspace(-2, 7, points):
        for slope in (0.0, 0.1, 0.5, 1.0, 3.0, 10.0):
            z = complex(x, -x * slope)
            w = scale * z
            stages = []
            for i in range(m.size):
                point = 1.0 + sum(a[i, j] * stages[j] for j in range(i))
                value = gamma * z * point + sum(c[i, j] * stages[j] for j in range(i))
                stages.append(value / (1.0 - gamma * w))
            worst = max(worst, abs(1.0 + sum(m[j] * stages[j] for j in range(m.size))))
    return worst


@kernel
def _error_norm(error, state, y_new, atol, rtol, rms):
    """(norm, index of the largest ratio) of the error estimate: the ratios |error| / (atol +
    rtol · max(|y_n|, |y_n+1|)) of the states with a finite atol, their maximum (``rms`` 0)
    or their root mean square (``rms`` 1, Hairer and Wanner, Solving ODEs I, eq. II.4.11).
    A non-finite ratio gives an infinite norm."""
    largest = 0.0
    total = 0.0
    count = 0
    worst = -1
    for k in range(error.size):
        if not atol[k] < math.inf:
            if not math.isfinite(error[k]):
                return math.inf, k
            continue
        scale = atol[k] + rtol[k] * max(abs(state[k]), abs(y_new[k]))
        ratio = abs(error[k]) / scale
        if not ratio <= largest:  # also catches NaN
            largest = ratio if math.isfinite(ratio) else math.inf
            worst = k
        total += ratio * ratio
        count += 1
    if rms == 0.0 or not math.isfinite(largest) or count == 0:
        return largest, worst
    return math.sqrt(total / count), worst


@kernel
def _accepted_factor(norm, previous_norm, exponent, growth, settings):
    """Factor of the next step after an accepted one of error norm ``norm``: safety ·
    norm^(pi_current · e) · previous^(−pi_previous · e), e = −1 / (q + 1), clipped to
    [shrink_min, growth]. pi_current 1, pi_previous 0 is the classical (I) controller; 0.7 and
    0.4 the PI controller of Gustafsson, Lundh and Söderlind (BIT 28, 1988, 270-287), which
    damps the step-size oscillation of a step limited by stability rather than accuracy. The
    previous norm is the last accepted step's (none after a rejection: then I control)."""
    if norm <= 0.0:
        return growth
    factor = settings[P_SAFETY] * norm ** (settings[P_PI_CURRENT] * exponent)
    if settings[P_PI_PREVIOUS] != 0.0 and previous_norm > 0.0:
        factor *= previous_norm ** (-settings[P_PI_PREVIOUS] * exponent)
    return min(growth, max(settings[P_SHRINK_MIN], factor))


@kernel
def _copy(source, target):
    for i in range(source.size):
        target[i] = source[i]


@kernel
def _interpolate(theta, h, y0, f0, y1, f1, out):
    """Cubic Hermite interpolant of a step of length h at θ ∈ [0, 1] into ``out``."""
    theta2 = theta * theta
    theta3 = theta2 * theta
    c00 = 2.0 * theta3 - 3.0 * theta2 + 1.0
    c10 = (theta3 - 2.0 * theta2 + theta) * h
    c01 = 3.0 * theta2 - 2.0 * theta3
    c11 = (theta3 - theta2) * h
    for k in range(y0.size):
        out[k] = c00 * y0[k] + c10 * f0[k] + c01 * y1[k] + c11 * f1[k]


@kernel
def _edcs_snapshot(edcs, sampling, n_samples):
    """Save what the EDCS logic may change in ``n_samples`` samples (for a redo)."""
    edcs_state, ring, event_count = edcs[1], edcs[2], edcs[6]
    next_sample, saved_state, saved_ring, saved_counts = sampling[1], sampling[6], sampling[7], \
        sampling[8]
    for b in range(edcs_state.shape[0]):
        for k in range(edcs_state.shape[1]):
            saved_state[b, k] = edcs_state[b, k]
    saved_counts[0] = event_count[0]
    saved_counts[1] = next_sample[0]
    width = ring.shape[1]
    n = min(n_samples, saved_ring.shape[1] // 2)
    saved_counts[2] = n
    for b in range(ring.shape[0]):
        head = int(edcs_state[b, S_HEAD])
        for k in range(n):
            # the slots written from the head on, and from 0 on (a buffer reset at a switch-off)
            saved_ring[b, k] = ring[b, (head + k) % width]
            saved_ring[b, n + k] = ring[b, k % width]


@kernel
def _edcs_restore(edcs, sampling, bogie_authority):
    edcs_state, ring, event_count, axle_bogie, axle_authority = (
        edcs[1], edcs[2], edcs[6], edcs[8], edcs[9],
    )
    next_sample, saved_state, saved_ring, saved_counts = sampling[1], sampling[6], sampling[7], \
        sampling[8]
    width = ring.shape[1]
    n = saved_counts[2]
    for b in range(ring.shape[0]):
        head = int(saved_state[b, S_HEAD])
        for k in range(n):
            ring[b, k % width] = saved_ring[b, n + k]
        for k in range(n):
            ring[b, (head + k) % width] = saved_ring[b, k]
    for b in range(edcs_state.shape[0]):
        for k in range(edcs_state.shape[1]):
            edcs_state[b, k] = saved_state[b, k]
        bogie_authority[b] = edcs_state[b, S_AUTHORITY]
    for a in range(axle_bogie.size):
        axle_authority[a] = edcs_state[axle_bogie[a], S_AUTHORITY]
    event_count[0] = saved_counts[0]
    next_sample[0] = saved_counts[1]


@kernel
def _edcs_samples(t0, t1, torque1, speed1, edcs, sampling, bogie_authority, sample_time):
    """Run the EDCS logic at its sample instants in (t0, t1], signals interpolated linearly
    between (t0, ``sampling`` previous signals) and (t1, torque1/speed1).

    Returns (the first sample before t1 at which the authority moved, or −1 (the samples after
    it are then not run), whether it moved at all).
    """
    (params, edcs_state, ring, event_time, event_bogie, event_kind, event_count, trailing,
     axle_bogie, axle_authority) = edcs
    next_sample, torque0, speed0, torque_at, speed_at = (
        sampling[1], sampling[2], sampling[3], sampling[4], sampling[5],
    )
    moved = False
    span = t1 - t0
    while True:
        ts = next_sample[0] * sample_time
        if ts > t1 + TIME_EPS:
            break
        theta = 1.0
        if span > 0.0:
            theta = min(1.0, max(0.0, (ts - t0) / span))
        for w in range(torque0.size):
            torque_at[w] = torque0[w] + theta * (torque1[w] - torque0[w])
            speed_at[w] = speed0[w] + theta * (speed1[w] - speed0[w])
        edcs_update(
            ts, sample_time, torque_at, speed_at, trailing, params, edcs_state, ring,
            event_time, event_bogie, event_kind, event_count, axle_bogie, axle_authority,
        )
        next_sample[0] += 1
        changed = False
        for b in range(bogie_authority.size):
            if edcs_state[b, S_AUTHORITY] != bogie_authority[b]:
                changed = True
                bogie_authority[b] = edcs_state[b, S_AUTHORITY]
        if changed:
            moved = True
            if ts < t1 - TIME_EPS:
                return ts, True
    return -1.0, moved


@kernel
def _next_stop(t, t_end, state, k1, control, settings, stops, edcs_on, edcs_state,
               driver_on):
    """(time, kind) of the first stop after t (see the module docstring); ``t_end`` is one
    (inf: none)."""
    position_stops, position_next, time_stops, time_next, index_s, index_speed = stops
    stop = t_end
    kind = STOP_EXACT
    if driver_on:
        sample = control[A_DRIVER_NEXT] * settings[P_DRIVER_TIME]
        if sample < stop:
            stop = sample
    if control[A_EDCS_STOP] > t + TIME_EPS and control[A_EDCS_STOP] < stop:
        stop = control[A_EDCS_STOP]
    if edcs_on:
        ramping = False
        for b in range(edcs_state.shape[0]):
            mode = int(edcs_state[b, S_MODE])
            if mode == MODE_TURNING_OFF or mode == MODE_TURNING_ON:
                ramping = True
        if ramping:
            sample_time = settings[P_SAMPLE_TIME]
            sample = (math.floor(t / sample_time + 1e-9) + 1.0) * sample_time
            if sample < stop:
                stop = sample
    if time_next[0] < time_stops.size:
        at = time_stops[time_next[0]]
        if at < stop:
            stop = at
            kind = STOP_TIME
    if position_next[0] < position_stops.size:
        s = state[index_s]
        speed = state[index_speed]
        if speed > 1e-6:
            distance = position_stops[position_next[0]] - s
            acceleration = k1[index_speed]
            # s + V τ + a τ²/2 = stop, the root nearest to distance / V
            reach = distance / speed
            root = speed * speed + 2.0 * acceleration * distance
            if acceleration != 0.0 and root > 0.0:
                reach = 2.0 * distance / (speed + math.sqrt(root))
            if t + reach < stop:
                stop = t + reach
                kind = STOP_POSITION
    return stop, kind


@kernel
def _pass_stops(t, state, stops):
    """Move the stop pointers past every stop at or behind (t, position)."""
    position_stops, position_next, time_stops, time_next, index_s, _ = stops
    s = state[index_s]
    while position_next[0] < position_stops.size and position_stops[position_next[0]] <= s:
        position_next[0] += 1
    while time_next[0] < time_stops.size and time_stops[time_next[0]] <= t:
        time_next[0] += 1


@kernel
def _driver_samples(t, state, driver, control, settings):
    """Run the speed-profile driver at its sample instants up to t (steps end on them, so one
    is due at most), as the fixed-step engine runs it at a step's start: its torque is written
    into the torque program and held until the next sample; standing at a stop, the state's
    velocities are set to zero once and the state is then held (``at_rest``).

    Returns True when the right-hand side at (t, state) has changed (a new torque, the state
    set to rest, the rest ended).
    """
    (driver_on, index_s, index_speed, driver_params, limit_s, limit_v, stop_s, stop_dwell,
     driver_state, stop_times, program, at_rest, velocity_start) = driver
    period = settings[P_DRIVER_TIME]
    changed = False
    while control[A_DRIVER_NEXT] * period <= t + TIME_EPS:
        sample = control[A_DRIVER_NEXT] * period
        before = program[A_BASE]
        program[A_BASE] = speed_profile_step(
            sample, period, state[index_s], state[index_speed], driver_params, limit_s, limit_v,
            stop_s, stop_dwell, driver_state, stop_times,
        )
        if program[A_BASE] != before:
            changed = True
        rest = standing(driver_state, stop_dwell)
        if rest > 0.0 and at_rest[0] == 0.0:
            # standing at a stop: every velocity (bodies, spins, the speed) to zero, held so
            for k in range(velocity_start, index_s):
                state[k] = 0.0
            state[index_speed] = 0.0
        if rest != at_rest[0]:
            changed = True
        at_rest[0] = rest
        control[A_DRIVER_NEXT] += 1.0
    return changed


# The parts of run_adaptive's step that call the right-hand side (directly or through the
# Jacobian) are inlined into it by numba (``inline=True``); the others are plain kernels. numba
# links every callee's module into its caller's library and optimises and generates the
# machine code of the whole again: as separate kernels each part calling rhs did so for rhs
# and all its callees, which raised the cold compile of the first run by a third
# (bench/bench_cold_start.py: 44.8 s CPU in the compile probe against 32.8 s before the
# split). The small parts cost about 0.1 s each as kernels of their own.
@kernel
def _take_record(t, record_index, state, diagnostics, bogie_authority, output):
    """Record number ``record_index`` at t, into row record_index − record_base of the
    records; ``output`` = (records, driver state, recorded driver entries, record_base).

    Returns (the next record index, False), or (record_index, True) when the rows given are
    full.
    """
    records, driver_state, recorded_driver, record_base = output
    row = record_index - record_base
    if row >= records[0].size:
        return record_index, True
    record(row, t, state, diagnostics, bogie_authority, records, driver_state,
           recorded_driver)
    return record_index + 1, False


@kernel(inline=True)
def _edcs_at_start(t, state, k1, args, diagnostics, counters, edcs_on, edcs, sampling,
                   bogie_authority, signals, sample_time):
    """The EDCS samples up to the start of a run (t = 0), on the signals of this state (k1
    re-evaluated when the authority moved); the previous signals ``sampling`` holds set to
    this state's. ``signals`` = (torque requests, wheel speeds, the two at a step's end)."""
    torque_request, wheel_speed = signals[0], signals[1]
    torque_prev, speed_prev = sampling[2], sampling[3]
    if edcs_on and sampling[1][0] * sample_time <= t + TIME_EPS:
        _copy(torque_request, torque_prev)
        _copy(wheel_speed, speed_prev)
        _, moved = _edcs_samples(t, t, torque_request, wheel_speed, edcs, sampling,
                                 bogie_authority, sample_time)
        if moved:
            rhs(t, state, k1, *args, diagnostics)
            counters[C_RHS] += 1
    _copy(torque_request, torque_prev)
    _copy(wheel_speed, speed_prev)


@kernel(inline=True)
def _hold_standing(t, end_stop, record_index, n_records, interval, state, k1, args,
                   diagnostics, counters, edcs_on, edcs, sampling, bogie_authority, signals,
                   output, driver, stops, control, settings):
    """Standing at a stop: the state held up to the driver's next sample (or ``end_stop``),
    with its records and the EDCS's samples of the held state; then the driver samples.

    Returns (t, record_index, status).
    """
    torque_request, wheel_speed, torque_now, speed_now = signals
    torque_prev, speed_prev = sampling[2], sampling[3]
    sample_time = settings[P_SAMPLE_TIME]
    t_next = min(control[A_DRIVER_NEXT] * settings[P_DRIVER_TIME], end_stop)
    while record_index < n_records:
        t_record = record_index * interval
        if t_record > t_next + 1e-12:
            break
        record_index, full = _take_record(t_record, record_index, state, diagnostics,
                                          bogie_authority, output)
        if full:
            return t, record_index, STATUS_RECORDS_FULL
    if edcs_on:
        # the EDCS keeps sampling (the signals of the held state)
        _copy(torque_request, torque_now)
        _copy(wheel_speed, speed_now)
        _copy(torque_now, torque_prev)
        _copy(speed_now, speed_prev)
        while sampling[1][0] * sample_time <= t_next + TIME_EPS:
            inside, _ = _edcs_samples(t, t_next, torque_now, speed_now, edcs, sampling,
                                      bogie_authority, sample_time)
            if inside < 0.0:
                break
    control[A_HELD_TIME] += t_next - t
    t = t_next
    _pass_stops(t, state, stops)
    _driver_samples(t, state, driver, control, settings)
    if driver[11][0] == 0.0:
        control[A_FORCE_JACOBIAN] = 1.0  # moving again: a fresh W for the first step
    status = rhs(t, state, k1, *args, diagnostics)
    counters[C_RHS] += 1
    _copy(torque_request, torque_prev)
    _copy(wheel_speed, speed_prev)
    return t, record_index, status


@kernel(inline=True)
def _step_over(t, stop, kind, state, k1, args, diagnostics, counters, stops):
    """A discontinuity as good as reached (within 2 ``MARGIN``): step over it and start afresh
    a hair behind it (k1 re-evaluated there). Returns the new t."""
    position_stops, position_next, _, _, index_s, index_speed = stops
    if kind == STOP_POSITION:
        state[index_s] = position_stops[position_next[0]] + MARGIN * max(
            state[index_speed], 0.0
        )
    else:
        t = stop + MARGIN
    _pass_stops(t, state, stops)
    rhs(t, state, k1, *args, diagnostics)
    counters[C_RHS] += 1
    return t


@kernel
def _step_to_stop(t, h, stop, kind):
    """The step from t of proposed size h, shortened to end on the stop (a hair before a
    discontinuity) when it would reach it, halved into two even steps when it would nearly.

    Returns (h, whether the step ends on the stop).
    """
    landing = False
    if stop - t <= h * (1.0 + 1e-9):
        h = stop - t
        landing = True
        if kind != STOP_EXACT:
            h -= MARGIN
    elif stop - t < 1.5 * h:
        h = 0.5 * (stop - t)  # two even steps rather than a long and a tiny one
    return h, landing


@kernel(inline=True)
def _prepare_matrices(t, h, landing, state, k1, args, diagnostics, blocks, jacobian,
                      axle_authority, gamma, control, settings, counters):
    """The factorised matrices (I − γ h W) for a step of size h from t: a new Jacobian when
    forced, stale (``P_JACOBIAN_INTERVAL``) or the drives' loops changed, else a new
    factorisation when h left the band around h_f (:data:`CONTROLLER`; steps shortened to a
    stop keep a larger h_f).

    Returns 0 (kept), 1 (new Jacobian) or 2 (re-factorised), for the step log.
    """
    authority_at_update, saturated_at_update, torque_limit = jacobian
    refresh = control[A_FORCE_JACOBIAN] != 0.0 or control[A_FACTOR_STEP] == 0.0
    if t - control[A_JACOBIAN_TIME] >= settings[P_JACOBIAN_INTERVAL]:
        refresh = True
    if drive_loops_changed(axle_authority, authority_at_update, diagnostics,
                           saturated_at_update, torque_limit, True):
        refresh = True
    if refresh:
        note_drive_loops(axle_authority, authority_at_update, diagnostics, saturated_at_update,
                         torque_limit)
        compute_jacobian(t, state, k1, args, blocks, counters, diagnostics)
        control[A_JACOBIAN_TIME] = t
        control[A_POSITION_TIME] = t
        control[A_FORCE_JACOBIAN] = 0.0
        factor_blocks(gamma * h, blocks, counters)
        control[A_FACTOR_STEP] = h
        return 1.0
    factor_step = control[A_FACTOR_STEP]
    if h > settings[P_REFACTOR_UP] * factor_step or (
        h < settings[P_REFACTOR_DOWN] * factor_step and not landing
    ):
        factor_blocks(gamma * h, blocks, counters)
        control[A_FACTOR_STEP] = h
        return 2.0
    return 0.0


@kernel
def _embedded_solution(state, stages, stage_m, stage_e, y_new, error):
    """The step's end y_new = y + Σ m_j u_j and the error estimate Σ e_j u_j."""
    for k in range(state.size):
        increment = 0.0
        estimate = 0.0
        for j in range(stage_m.size):
            increment += stage_m[j] * stages[j, k]
            estimate += stage_e[j] * stages[j, k]
        y_new[k] = state[k] + increment
        error[k] = estimate


@kernel
def _log_attempt(log, log_count, t, h, norm, matrices, kind, landing, worst):
    """One row of the step log (:data:`L_TIME` ...) while it has room."""
    if log_count[0] < log.shape[0]:
        row = log_count[0]
        log[row, L_TIME] = t
        log[row, L_STEP] = h
        log[row, L_NORM] = norm
        log[row, L_OUTCOME] = 0.0 if norm <= 1.0 else 1.0
        log[row, L_JACOBIAN] = matrices
        log[row, L_STOP] = kind + 1.0 if landing else 0.0
        log[row, L_WORST] = worst
        log_count[0] += 1


@kernel
def _reject(t, h, norm, exponent, control, settings, counters):
    """A rejected step of size h from t: the next attempt's size, the Jacobian renewed after
    ``P_REJECTIONS_RENEW`` rejections in a row. Returns True when that size is below
    ``P_MIN_STEP`` (the run stops)."""
    counters[C_REJECTED] += 1
    factor = 0.25
    if math.isfinite(norm):
        factor = max(settings[P_SHRINK_MIN], settings[P_SAFETY] * norm**exponent)
    control[A_STEP] = h * factor
    control[A_REJECT_STREAK] += 1.0
    control[A_PREVIOUS_NORM] = 0.0  # after a rejection: I control
    renew = control[A_REJECT_STREAK] >= settings[P_REJECTIONS_RENEW]
    if renew and control[A_JACOBIAN_TIME] != t:
        control[A_FORCE_JACOBIAN] = 1.0
    return control[A_STEP] < settings[P_MIN_STEP]


@kernel
def _end_point(t, h, stop, kind, landing, y_new, stops):
    """The time of the step's end; a step landing on a discontinuity ends a hair past it (in
    time, or in position: y_new's s moved)."""
    position_stops, position_next, _, _, index_s, index_speed = stops
    t_new = t + h
    if landing:
        if kind == STOP_EXACT:
            t_new = stop
        elif kind == STOP_TIME:
            t_new = stop + MARGIN
        else:  # a hair past the discontinuity in position
            y_new[index_s] = position_stops[position_next[0]] + MARGIN * max(
                y_new[index_speed], 0.0
            )
    return t_new


@kernel(inline=True)
def _dense_records(t, t_new, record_index, n_records, interval, state, k1, y_new, k_next,
                   stage, k_stage, diag_stage, args, counters, bogie_authority, output):
    """The records at the instants in (t, t_new) by dense output (the cubic Hermite
    interpolant of the step, the right-hand side there for the forces; the authority is the
    step's). A record instant at t_new itself is left to the accepted step, taken after the
    EDCS and the driver have sampled there (as the fixed-step engine records a step's start
    after its controllers' updates).

    Returns (record_index, whether a record is due at t_new, whether the rows are full).
    """
    span = t_new - t
    while record_index < n_records:
        t_record = record_index * interval
        if t_record > t_new + 1e-12:
            break
        if t_record >= t_new - 1e-12 or span <= 0.0:
            return record_index, True, False
        if record_index - output[3] >= output[0][0].size:
            return record_index, False, True
        theta = min(1.0, max(0.0, (t_record - t) / span))
        _interpolate(theta, span, state, k1, y_new, k_next, stage)
        rhs(t_record, stage, k_stage, *args, diag_stage)
        counters[C_RHS] += 1
        record_index, _ = _take_record(t_record, record_index, stage, diag_stage,
                                       bogie_authority, output)
    return record_index, False, False


@kernel
def _edcs_in_step(t, t_new, torque_now, speed_now, edcs_on, edcs, sampling, bogie_authority,
                  sample_time, control, counters, log, log_count):
    """The EDCS samples in (t, t_new] of a step about to be accepted. When a sample inside
    the step moved the authority, the EDCS is restored to the step's start and the step is to
    be redone ending on that sample (``A_EDCS_STOP``).

    Returns (redo, whether the authority moved at t_new).
    """
    if not (edcs_on and sampling[1][0] * sample_time <= t_new + TIME_EPS):
        return False, False
    samples = int(math.floor(t_new / sample_time + 1e-9)) - sampling[1][0] + 1
    _edcs_snapshot(edcs, sampling, samples)
    inside, moved = _edcs_samples(t, t_new, torque_now, speed_now, edcs, sampling,
                                  bogie_authority, sample_time)
    if inside >= 0.0:
        _edcs_restore(edcs, sampling, bogie_authority)
        control[A_EDCS_STOP] = inside
        counters[C_EDCS_REDOS] += 1
        if log_count[0] > 0 and log_count[0] <= log.shape[0]:
            log[log_count[0] - 1, L_OUTCOME] = 2.0
        return True, moved
    return False, moved


@kernel(inline=True)
def _at_accepted_end(t, state, k1, args, diagnostics, counters, moved, record_at_end,
                     record_index, driver, sampling, signals, bogie_authority, output, stops,
                     control, settings):
    """At the end (t, state) of an accepted step, k1 and ``diagnostics`` its right-hand side:
    the driver samples; k1 re-evaluated when the right-hand side changed at t (``moved``: the
    EDCS authority, or the driver's torque or rest); the record due at t; the EDCS's previous
    signals set to these; the stops passed.

    Returns (record_index, whether the record rows are full).
    """
    torque_request, wheel_speed, torque_now, speed_now = signals
    if driver[0] and _driver_samples(t, state, driver, control, settings):
        moved = True  # a new driver torque (or the state set to rest) from t on
    if moved:  # the right-hand side changed at t: the next step starts from the new one
        rhs(t, state, k1, *args, diagnostics)
        counters[C_RHS] += 1
        _copy(torque_request, torque_now)
        _copy(wheel_speed, speed_now)
    if record_at_end:
        record_index, full = _take_record(t, record_index, state, diagnostics,
                                          bogie_authority, output)
        if full:
            return record_index, True
    _copy(torque_now, sampling[2])
    _copy(speed_now, sampling[3])
    _pass_stops(t, state, stops)
    return record_index, False


@kernel
def _accepted(h, norm, landing, exponent, control, settings, counters):
    """The statistics of an accepted step of size h and the next step's proposal:
    h · :func:`_accepted_factor` (clipped to shrink_min, growth_max), no growth right after a
    rejection, growth below ``hold_growth`` and a decrease by ``hold_shrink`` or less not
    taken; a step shortened to a stop keeps the proposal."""
    counters[C_ACCEPTED] += 1
    if landing:
        counters[C_LANDINGS] += 1
    if h < control[A_MIN_STEP]:
        control[A_MIN_STEP] = h
    if h > control[A_MAX_STEP]:
        control[A_MAX_STEP] = h
    if not landing and h < control[A_MIN_FREE_STEP]:
        control[A_MIN_FREE_STEP] = h
    growth = settings[P_GROWTH_MAX] if control[A_REJECT_STREAK] == 0.0 else 1.0
    factor = _accepted_factor(norm, control[A_PREVIOUS_NORM], exponent, growth, settings)
    control[A_PREVIOUS_NORM] = norm
    if factor > 1.0 and factor < settings[P_HOLD_GROWTH]:
        factor = 1.0
    if factor < 1.0 and factor >= settings[P_HOLD_SHRINK]:
        factor = 1.0
    if not (landing and h < control[A_STEP]):
        control[A_STEP] = h * factor
    control[A_REJECT_STREAK] = 0.0


@kernel(entry=True)
def run_adaptive(
    t, t_end, final, state,
    record_index, record_base, n_records, record_time, record_state, record_diag,
    record_authority, record_driver, recorded_driver,
    args, work, edcs_on, edcs, wheel_speed, torque_request, bogie_authority, sampling, safety,
    blocks, jacobian, tableau, tolerance, stops, control, settings, counters, log, log_count,
    driver,
):
    """Advance from (t, state) with error-controlled Rosenbrock-W steps, in place, to the first
    accepted step at or past ``t_end`` (``final``: the last step ends on t_end exactly).

    Returns (t, record_index, status). Records every record instant k · settings[
    P_RECORD_INTERVAL] passed, for k < ``n_records`` (global record numbers; record k goes into
    row k − ``record_base`` of ``record_*``, :class:`tramdyn.sim.records.RecordBuffer`, which
    must have room for every record instant up to a step past t_end), by dense output: the
    cubic Hermite interpolant of the step (states and derivatives at both ends, third order)
    and the right-hand side at it for the forces, so that the trajectory does not depend on
    the output rate. ``record_driver`` receives the driver's state entries
    ``recorded_driver``.

    ``work`` = (k1, k_next, y_new, stage point, stage derivative, error, diagnostics,
    diagnostics at the step's end, diagnostics of the stages, torque requests and wheel
    speeds at the step's end). ``sampling`` = (EDCS sample period (unused: settings), next
    sample index [1], previous torque requests, previous wheel speeds, interpolated torque
    requests, interpolated wheel speeds, saved EDCS state, saved ring slots, saved counters
    [3]); the EDCS watches the ESCS's torque requests (``torque_request``, written by the
    right-hand side). ``jacobian`` = (authority per axle and saturated flag per wheel at the
    last update, torque limit of the references). ``tableau`` = :func:`embedded_tableau` +
    stage storage. ``tolerance`` = (atol, rtol) per state (atol inf: not in the norm).
    ``stops`` = (vehicle positions of discontinuities, sorted; next index [1]; times of
    discontinuities, sorted; next index [1]; index of s; index of V). ``control``,
    ``settings``: the A_* and P_* arrays. ``safety`` as in
    :func:`tramdyn.sim.integrate.run_chunk`. ``log`` (rows × N_LOG) receives one row per
    attempted step while ``log_count[0]`` is below its size. ``driver`` as in
    :func:`tramdyn.sim.integrate.run_chunk`: with it on, the driver is a sampled controller
    (:func:`_driver_samples`) every settings[P_DRIVER_TIME], every sample a stop.
    """
    (k1, k_next, y_new, stage, k_stage, error, diagnostics, diag_next, diag_stage, torque_now,
     speed_now) = work
    stage_a, stage_c, stage_m, stage_e, stage_time, gamma, embedded_order, stages = tableau
    exponent = -1.0 / (embedded_order + 1.0)
    driver_on = driver[0]
    sample_time = settings[P_SAMPLE_TIME]
    interval = settings[P_RECORD_INTERVAL]
    records = (record_time, record_state, record_diag, record_authority, record_driver)
    output = (records, driver[8], recorded_driver, record_base)
    signals = (torque_request, wheel_speed, torque_now, speed_now)

    if driver_on:
        _driver_samples(t, state, driver, control, settings)
    status = rhs(t, state, k1, *args, diagnostics)
    counters[C_RHS] += 1
    if status != 0:
        return t, record_index, status
    _edcs_at_start(t, state, k1, args, diagnostics, counters, edcs_on, edcs, sampling,
                   bogie_authority, signals, sample_time)
    _pass_stops(t, state, stops)
    if record_index < n_records and t >= record_index * interval - 1e-9:
        record_index, full = _take_record(t, record_index, state, diagnostics, bogie_authority,
                                          output)
        if full:
            return t, record_index, STATUS_RECORDS_FULL
    end_stop = t_end if final else math.inf
    while t < t_end - TIME_EPS:
        if driver_on and driver[11][0] > 0.0:
            t, record_index, status = _hold_standing(
                t, end_stop, record_index, n_records, interval, state, k1, args, diagnostics,
                counters, edcs_on, edcs, sampling, bogie_authority, signals, output, driver,
                stops, control, settings,
            )
            if status != 0:
                return t, record_index, status
            continue
        # -- the step size, to the next stop ----------------------------------------------
        stop, kind = _next_stop(t, end_stop, state, k1, control, settings, stops, edcs_on,
                                edcs[1], driver_on)
        if kind != STOP_EXACT and stop - t <= 2.0 * MARGIN:
            t = _step_over(t, stop, kind, state, k1, args, diagnostics, counters, stops)
            continue
        h, landing = _step_to_stop(t, min(control[A_STEP], settings[P_MAX_STEP]), stop, kind)
        # -- one step (W = (h_f / h) J: the factorised matrices serve any h near h_f) --------
        matrices = _prepare_matrices(t, h, landing, state, k1, args, diagnostics, blocks,
                                     jacobian, edcs[9], gamma, control, settings, counters)
        rosenbrock_stages(t, h, state, k1, stage, k_stage, diag_stage, args, stage_a, stage_c,
                          stage_time, gamma * h, stages, blocks, counters)
        _embedded_solution(state, stages, stage_m, stage_e, y_new, error)
        if settings[P_FILTER_ERROR] != 0.0:
            # (I − γ h_f W)⁻¹ on the estimate: bounded for the stiff components, where the
            # embedded solution (not L-stable) differs from the L-stable one by O(1)
            solve_blocks(blocks, error)
        norm, worst = _error_norm(error, state, y_new, tolerance[0], tolerance[1],
                                  settings[P_NORM])
        _log_attempt(log, log_count, t, h, norm, matrices, kind, landing, worst)
        if not norm <= 1.0:
            if _reject(t, h, norm, exponent, control, settings, counters):
                return t, record_index, STATUS_STEP_TOO_SMALL
            continue
        # -- accepted so far: the end point, its records and EDCS samples --------------------
        t_new = _end_point(t, h, stop, kind, landing, y_new, stops)
        status = rhs(t_new, y_new, k_next, *args, diag_next)
        counters[C_RHS] += 1
        _copy(torque_request, torque_now)
        _copy(wheel_speed, speed_now)
        records_before = record_index
        record_index, record_at_end, full = _dense_records(
            t, t_new, record_index, n_records, interval, state, k1, y_new, k_next, stage,
            k_stage, diag_stage, args, counters, bogie_authority, output,
        )
        if full:
            return t, record_index, STATUS_RECORDS_FULL
        redo, moved = _edcs_in_step(t, t_new, torque_now, speed_now, edcs_on, edcs, sampling,
                                    bogie_authority, sample_time, control, counters, log,
                                    log_count)
        if redo:
            record_index = records_before
            continue
        # -- accepted ------------------------------------------------------------------------
        _copy(y_new, state)
        t = t_new
        k1, k_next = k_next, k1
        diagnostics, diag_next = diag_next, diagnostics
        record_index, full = _at_accepted_end(
            t, state, k1, args, diagnostics, counters, moved, record_at_end, record_index,
            driver, sampling, signals, bogie_authority, output, stops, control, settings,
        )
        if full:
            return t, record_index, STATUS_RECORDS_FULL
        _accepted(h, norm, landing, exponent, control, settings, counters)
        if landing and kind == STOP_POSITION:
            control[A_STEP] *= settings[P_POSITION_LANDING_FACTOR]
        if (landing and kind == STOP_POSITION and blocks[25][0] >= 0
                and settings[P_POSITION_REFRESH] != 0.0):
            # past a position stop the rails' slopes have stepped: W's position column anew
            position_column(t, state, k1, args, blocks, counters)
            control[A_POSITION_TIME] = t
        elif (blocks[25][0] >= 0
              and t - control[A_POSITION_TIME] >= settings[P_POSITION_INTERVAL]):
            # the rails' slopes change along s (the spline): the column follows them
            position_column(t, state, k1, args, blocks, counters)
            control[A_POSITION_TIME] = t
        # -- derailment criterion: Y/Q over the distance run ---------------------------------
        if derailed(diagnostics, safety, abs(state[safety[3]]) * h):
            return t, record_index, 3
        if status != 0:
            return t, record_index, status
    return t, record_index, 0
