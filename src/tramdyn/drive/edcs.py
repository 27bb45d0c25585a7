"""Electronic Differential Control System: switches each bogie's electric shaft off in curves
and on again on tangent track (paper sections 4.3 and 5). Discrete time: the engine calls
:func:`edcs_update` once per step, between steps, with the torque requests of the ESCS (the
reference torques "required by the ESCS", before the drive's limit: paper 4.3.1) and the wheel
speeds of the state just reached; the authority it sets holds during the next step.

State machine of one bogie, watching its trailing axle (every number a parameter):

* ``ON`` (authority 1): the torque-request difference |T_req,R - T_req,L| is compared with
  ``torque_threshold``; when it has been above at every update from t0 to t0 + ``hold_time``
  (a dip below resets t0), the shaft switches off: event ``off`` at that update.
* ``TURNING_OFF``: authority a(t) = 1 - r_off (t - t_event), r_off = 1/``switch_off_time``
  (step mode; 0 s: at once) or ``ramp_rate`` (smooth mode); when it reaches 0: ``OFF``.
* ``OFF`` (authority 0): from the update after the one that reached 0 (so nothing from before
  the switch-off, not even the ramp, is averaged) the trailing wheels' speed difference
  w_L - w_R is pushed into a ring buffer of N = round(``average_window`` / dt) samples; once
  the buffer is full, when |moving average| < ``speed_threshold`` (or the average of |w_L -
  w_R| with ``average: absolute``): event ``on``.
* ``TURNING_ON``: a(t) = a0 + r_on (t - t_event) up to 1, then ``ON`` with the hold timer
  cleared.

Two criteria for the switch-on (``criterion``; the switch-off is the paper's in both):

* ``paper`` (sections 4.3.2 and 5): 'on' at the first update whose moving average over
  ``average_window`` is below ``speed_threshold``. The delay after the curve's exit then
  depends on the curve: the average falls from the curve's speed difference dw_c to about 0
  over the window and crosses the threshold after about W (1 - w_th / dw_c), 0.5-1.9 s over
  R 25-300 m at 0.5-0.8 m/s^2 with W = 2 s. On a reverse curve the shaft therefore comes on
  on a short tangent between the curves (and the signed average passes through zero where
  the speed difference changes sign).
* ``improved``: the moving average over the shorter ``tangent_window`` must stay below
  ``speed_threshold`` for ``tangent_time`` without a break (a rise above resets the timer, as
  a dip resets the hold timer of the switch-off): the trailing wheels have rolled at one
  speed for that long. The delay after the exit is about tangent_time plus a fraction of the
  short window, nearly independent of the curve, and a tangent shorter than that between two
  curves (or the sign change of an S-curve) does not switch the shaft on.
* ``tolerant``: as ``improved``, but the time below the threshold is summed over the stretch,
  and an excursion above it that ends within one ``tangent_window`` neither counts nor breaks
  the stretch (a longer one does). Why: after a curve's exit at 12-15.5 m/s the free trailing
  wheels overshoot to the opposite speed difference while the wheelset recentres (0.05-0.13
  rad/s for about 2 s; a speed difference from the same rolling-radius difference grows with
  the speed), and the short average crosses 0.10 rad/s for a few steps, which reset
  ``improved``'s timer (on 5-6 s after the exit). An excursion shorter than the window is not a
  sustained speed difference; every curve of the envelope keeps the average above the
  threshold for far longer (at least 1.9 s: 30 m at 15.5 m/s), so the S-curve still resets.

Times are compared as time stamps with a tolerance of half a step, so thresholds and times
hold to one step. The running sum of the buffer is recomputed whenever the buffer wraps, which
bounds its round-off. Events go into preallocated arrays with a counter; the counter goes on
counting past the capacity, so an overflow is visible. A run sizes the arrays with
:func:`event_capacity` (the most events its number of steps allows), up to :data:`MAX_EVENTS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

# modes
MODE_ON = 0
MODE_TURNING_OFF = 1
MODE_OFF = 2
MODE_TURNING_ON = 3
MODE_NAMES = ("on", "turning off", "off", "turning on")

# event kinds
EVENT_OFF = 0
EVENT_ON = 1
EVENT_KINDS = ("off", "on")

# parameter array
C_TORQUE_THRESHOLD = 0  #: [N m]
C_HOLD_TIME = 1  #: [s]
C_OFF_RATE = 2  #: authority decrease per second [1/s] (inf: at once)
C_ON_RATE = 3  #: authority increase per second [1/s] (inf: at once)
C_WINDOW_SAMPLES = 4  #: N, samples of the moving average
C_SPEED_THRESHOLD = 5  #: [rad/s]
C_ABSOLUTE = 6  #: 1: average |w_L - w_R|, 0: |average of w_L - w_R|
C_TIME_STEP = 7  #: dt the buffer was sized for [s]
C_CRITERION = 8  #: 0: paper, 1: improved
C_TANGENT_TIME = 9  #: improved: time the average must stay below the threshold [s]
N_EDCS_PARAMS = 10

CRITERIA = ("paper", "improved", "tolerant")
CRITERION_PAPER = 0
CRITERION_IMPROVED = 1
CRITERION_TOLERANT = 2

# state of one bogie (one row of a float64 array)
S_MODE = 0
S_AUTHORITY = 1  #: shaft authority a in [0, 1]
S_ABOVE = 2  #: 1 while the torque difference is above the threshold
S_ABOVE_SINCE = 3  #: [s] first update of the present crossing
S_RAMP_START = 4  #: [s] time of the last switching event
S_RAMP_FROM = 5  #: authority at that event
S_COUNT = 6  #: samples in the buffer
S_HEAD = 7  #: next slot of the ring buffer
S_SUM = 8  #: running sum of the buffer [rad/s]
S_AVERAGE = 9  #: last moving average [rad/s] (NaN until the buffer is full)
S_TORQUE_DIFFERENCE = 10  #: last |T_req,R - T_req,L| of the trailing axle [N m]
S_BELOW = 11  #: improved: 1 while the average is below the speed threshold
S_BELOW_SINCE = 12  #: [s] first update of the present stretch below it
S_BELOW_TIME = 13  #: tolerant: time [s] below the threshold since the stretch began
S_EXCURSION = 14  #: tolerant: 1 while the average is above the threshold within a stretch
S_EXCURSION_SINCE = 15  #: [s] first update of the present excursion
N_EDCS_STATE = 16


def edcs_parameter_array(
    time_step: float,
    torque_threshold: float = 4000.0,
    hold_time: float = 0.5,
    switch_off_time: float = 0.1,
    switch_on_time: float = 0.1,
    average_window: float = 2.0,
    speed_threshold: float = 0.05,
    switching: str = "step",
    ramp_rate: float = 1.0,
    average: str = "signed",
    criterion: str = "paper",
    tangent_window: float = 0.5,
    tangent_time: float = 2.7,
) -> np.ndarray:
    """The EDCS parameter array for a fixed step ``time_step`` [s] (defaults: the paper's;
    ``tangent_window`` and ``tangent_time`` [s] are used by ``criterion="improved"`` only,
    whose moving average runs over ``tangent_window`` instead of ``average_window``)."""
    checks = (
        ("edcs.time_step", time_step, time_step > 0.0, "positive"),
        ("edcs.torque_threshold", torque_threshold, torque_threshold > 0.0, "positive"),
        ("edcs.hold_time", hold_time, hold_time >= 0.0, "zero or positive"),
        ("edcs.switch_off_time", switch_off_time, switch_off_time >= 0.0, "zero or positive"),
        ("edcs.switch_on_time", switch_on_time, switch_on_time >= 0.0, "zero or positive"),
        ("edcs.average_window", average_window, average_window > 0.0, "positive"),
        ("edcs.speed_threshold", speed_threshold, speed_threshold > 0.0, "positive"),
        ("edcs.ramp_rate", ramp_rate, ramp_rate > 0.0, "positive"),
        ("edcs.tangent_window", tangent_window, tangent_window > 0.0, "positive"),
        ("edcs.tangent_time", tangent_time, tangent_time >= 0.0, "zero or positive"),
    )
    for key, value, ok, allowed in checks:
        if not (math.isfinite(value) and ok):
            raise InputError(key, value, allowed)
    if switching not in ("step", "smooth"):
        raise InputError("edcs.switching", switching, "'step' or 'smooth'")
    if average not in ("signed", "absolute"):
        raise InputError("edcs.average", average, "'signed' or 'absolute'")
    if criterion not in CRITERIA:
        raise InputError("edcs.criterion", criterion, "'paper', 'improved' or 'tolerant'")
    window_key, window = (("edcs.tangent_window", tangent_window)
                          if criterion in ("improved", "tolerant")
                          else ("edcs.average_window", average_window))
    samples = round(window / time_step)
    if samples < 1:
        raise InputError(window_key, window, f"at least one time step ({time_step} s)")
    out = np.zeros(N_EDCS_PARAMS)
    out[C_TORQUE_THRESHOLD] = torque_threshold
    out[C_HOLD_TIME] = hold_time
    if switching == "step":
        out[C_OFF_RATE] = math.inf if switch_off_time == 0.0 else 1.0 / switch_off_time
        out[C_ON_RATE] = math.inf if switch_on_time == 0.0 else 1.0 / switch_on_time
    else:
        out[C_OFF_RATE] = ramp_rate
        out[C_ON_RATE] = ramp_rate
    out[C_WINDOW_SAMPLES] = samples
    out[C_SPEED_THRESHOLD] = speed_threshold
    out[C_ABSOLUTE] = 1.0 if average == "absolute" else 0.0
    out[C_TIME_STEP] = time_step
    out[C_CRITERION] = float(CRITERIA.index(criterion))
    out[C_TANGENT_TIME] = tangent_time
    return out


#: the largest event buffer a run allocates (24 bytes an event: 25 MB); the paper's 2 s window
#: reaches it after 73 h of a four-bogie vehicle switching as fast as the logic can
MAX_EVENTS = 1 << 20


def event_capacity(params: np.ndarray, n_bogies: int, n_updates: int) -> int:
    """The most events ``n_updates`` updates of :func:`edcs_update` can record.

    Per bogie the events alternate off, on. Between an off at update u and the next on, the
    ring buffer is filled with N = params[C_WINDOW_SAMPLES] samples, one per update after u;
    the next off is checked at the update after the on's at the earliest. So the offs are at
    least N + 1 updates apart: at most ceil(n / (N + 1)) offs and as many ons (one more on for a
    bogie that starts off); hold time, ramps and the improved criterion's tangent time only
    lengthen the cycle.
    """
    per_bogie = 2 * (-(-int(n_updates) // (int(params[C_WINDOW_SAMPLES]) + 1))) + 1
    return int(n_bogies) * per_bogie


@kernel
def _record(t, bogie, kind, event_time, event_bogie, event_kind, event_count):
    k = event_count[0]
    if k < event_time.size:
        event_time[k] = t
        event_bogie[k] = bogie
        event_kind[k] = kind
    event_count[0] = k + 1


@kernel
def _ramp(t, row, rate, target, tolerance):
    """Authority on the ramp from the last event towards ``target`` (0 or 1); the target is
    reached at the update nearest to the end of the ramp (time stamps, half-step tolerance)."""
    start = row[S_RAMP_FROM]
    elapsed = t - row[S_RAMP_START]
    if math.isinf(rate) or elapsed >= abs(target - start) / rate - tolerance:
        return target
    if target > start:
        return start + rate * elapsed
    return start - rate * elapsed


@kernel
def edcs_update(
    t, dt, torque_request, wheel_speed, trailing_wheels, params, state, ring,
    event_time, event_bogie, event_kind, event_count, axle_bogie, axle_authority,
):
    """Advance the switching logic of every bogie to time t; write the axles' authorities.

    t [s], dt [s] (the step; must be the one ``params`` was made for), torque_request[nw] [N m]
    (the ESCS's requests, before the drive's limit) and wheel_speed[nw] [rad/s] at t,
    trailing_wheels[nb, 2] (int: left, right wheel of each bogie's trailing axle), params:
    :func:`edcs_parameter_array`, state[nb, N_EDCS_STATE], ring[nb, N] (N =
    params[C_WINDOW_SAMPLES]), event_time[m] [s], event_bogie[m] and event_kind[m] (int64),
    event_count[1] (int64), axle_bogie[na] (int: bogie of each axle), axle_authority[na] [-]
    (output: the authority of the axle's bogie).
    """
    tolerance = 0.5 * dt
    threshold = params[C_TORQUE_THRESHOLD]
    hold = params[C_HOLD_TIME]
    n_window = ring.shape[1]
    for b in range(state.shape[0]):
        row = state[b]
        left = trailing_wheels[b, 0]
        right = trailing_wheels[b, 1]
        difference = abs(torque_request[right] - torque_request[left])
        row[S_TORQUE_DIFFERENCE] = difference
        mode = int(row[S_MODE])
        if mode == MODE_ON:
            if difference > threshold:
                if row[S_ABOVE] == 0.0:
                    row[S_ABOVE] = 1.0
                    row[S_ABOVE_SINCE] = t
                if t - row[S_ABOVE_SINCE] >= hold - tolerance:
                    _record(t, b, EVENT_OFF, event_time, event_bogie, event_kind, event_count)
                    row[S_MODE] = MODE_TURNING_OFF
                    row[S_RAMP_START] = t
                    row[S_RAMP_FROM] = row[S_AUTHORITY]
                    row[S_ABOVE] = 0.0
                    mode = MODE_TURNING_OFF
            else:
                row[S_ABOVE] = 0.0
        elif mode == MODE_OFF:
            sample = wheel_speed[left] - wheel_speed[right]
            if params[C_ABSOLUTE] != 0.0:
                sample = abs(sample)
            head = int(row[S_HEAD])
            count = int(row[S_COUNT])
            if count == n_window:
                row[S_SUM] -= ring[b, head]
            else:
                count += 1
            ring[b, head] = sample
            row[S_SUM] += sample
            head += 1
            if head == n_window:
                head = 0
                # exact re-summation once per window bounds the running sum's round-off
                total = 0.0
                for k in range(count):
                    total += ring[b, k]
                row[S_SUM] = total
            row[S_HEAD] = head
            row[S_COUNT] = count
            if count == n_window:
                average = row[S_SUM] / n_window
                row[S_AVERAGE] = average
                switch_on = abs(average) < params[C_SPEED_THRESHOLD]
                if params[C_CRITERION] == CRITERION_IMPROVED:
                    # below the threshold for tangent_time without a break
                    if switch_on:
                        if row[S_BELOW] == 0.0:
                            row[S_BELOW] = 1.0
                            row[S_BELOW_SINCE] = t
                        switch_on = t - row[S_BELOW_SINCE] >= params[C_TANGENT_TIME] - tolerance
                    else:
                        row[S_BELOW] = 0.0
                elif params[C_CRITERION] == CRITERION_TOLERANT:
                    # below the threshold for tangent_time in all; an excursion above that ends
                    # within one window neither counts nor breaks the stretch, a longer one does
                    if switch_on:
                        if row[S_BELOW] == 0.0:
                            row[S_BELOW] = 1.0
                            row[S_BELOW_TIME] = 0.0
                        else:
                            row[S_BELOW_TIME] += dt
                        row[S_EXCURSION] = 0.0
                        switch_on = row[S_BELOW_TIME] >= params[C_TANGENT_TIME] - tolerance
                    elif row[S_BELOW] != 0.0:
                        if row[S_EXCURSION] == 0.0:
                            row[S_EXCURSION] = 1.0
                            row[S_EXCURSION_SINCE] = t
                        if t - row[S_EXCURSION_SINCE] >= n_window * dt - tolerance:
                            row[S_BELOW] = 0.0
                            row[S_EXCURSION] = 0.0
                if switch_on:
                    row[S_BELOW] = 0.0
                    _record(t, b, EVENT_ON, event_time, event_bogie, event_kind, event_count)
                    row[S_MODE] = MODE_TURNING_ON
                    row[S_RAMP_START] = t
                    row[S_RAMP_FROM] = row[S_AUTHORITY]
                    mode = MODE_TURNING_ON
        # ramps (also on the update of the event itself: zero change there)
        if mode == MODE_TURNING_OFF:
            authority = _ramp(t, row, params[C_OFF_RATE], 0.0, tolerance)
            row[S_AUTHORITY] = authority
            if authority <= 0.0:
                row[S_AUTHORITY] = 0.0
                row[S_MODE] = MODE_OFF
                row[S_COUNT] = 0.0
                row[S_HEAD] = 0.0
                row[S_SUM] = 0.0
                row[S_AVERAGE] = np.nan
                row[S_BELOW] = 0.0
                row[S_EXCURSION] = 0.0
        elif mode == MODE_TURNING_ON:
            authority = _ramp(t, row, params[C_ON_RATE], 1.0, tolerance)
            row[S_AUTHORITY] = authority
            if authority >= 1.0:
                row[S_AUTHORITY] = 1.0
                row[S_MODE] = MODE_ON
                row[S_ABOVE] = 0.0
    for a in range(axle_bogie.size):
        axle_authority[a] = state[axle_bogie[a], S_AUTHORITY]


@dataclass
class EdcsBuffers:
    """Everything :func:`edcs_update` needs besides the signals, allocated once."""

    params: np.ndarray
    state: np.ndarray
    ring: np.ndarray
    event_time: np.ndarray
    event_bogie: np.ndarray
    event_kind: np.ndarray
    event_count: np.ndarray

    @classmethod
    def allocate(
        cls, params: np.ndarray, n_bogies: int, max_events: int = 64, active: bool = True
    ) -> EdcsBuffers:
        """Buffers for ``n_bogies`` bogies, all shafts on (``active``) or all off."""
        if n_bogies < 1:
            raise InputError("n_bogies", n_bogies, "at least 1")
        if max_events < 1:
            raise InputError("max_events", max_events, "at least 1")
        state = np.zeros((n_bogies, N_EDCS_STATE))
        state[:, S_MODE] = MODE_ON if active else MODE_OFF
        state[:, S_AUTHORITY] = 1.0 if active else 0.0
        state[:, S_AVERAGE] = np.nan
        return cls(
            params=params,
            state=state,
            ring=np.zeros((n_bogies, int(params[C_WINDOW_SAMPLES]))),
            event_time=np.full(max_events, np.nan),
            event_bogie=np.full(max_events, -1, dtype=np.int64),
            event_kind=np.full(max_events, -1, dtype=np.int64),
            event_count=np.zeros(1, dtype=np.int64),
        )

    def update(self, t, torque_request, wheel_speed, trailing_wheels, axle_bogie,
               axle_authority) -> None:
        """:func:`edcs_update` with these buffers (the step is the one of ``params``)."""
        edcs_update(
            t, self.params[C_TIME_STEP], torque_request, wheel_speed, trailing_wheels,
            self.params, self.state, self.ring, self.event_time, self.event_bogie,
            self.event_kind, self.event_count, axle_bogie, axle_authority,
        )

    @property
    def overflowed(self) -> bool:
        return int(self.event_count[0]) > self.event_time.size

    @property
    def lost(self) -> int:
        """Events counted past the capacity (not kept)."""
        return max(0, int(self.event_count[0]) - self.event_time.size)

    def events(self) -> list[tuple[float, int, str]]:
        """The recorded events as (time [s], bogie index, 'off' | 'on')."""
        n = min(int(self.event_count[0]), self.event_time.size)
        return [
            (float(self.event_time[k]), int(self.event_bogie[k]),
             EVENT_KINDS[int(self.event_kind[k])])
            for k in range(n)
        ]

    def authority(self) -> np.ndarray:
        return self.state[:, S_AUTHORITY].copy()
