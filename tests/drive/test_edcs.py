"""EDCS switching logic on synthetic signals: hold time, ramps, no chattering, re-activation by
the moving average, events; the kernel against a slow list-based reference; bad input."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ENGINE_STEP

from tramdyn.drive import edcs
from tramdyn.drive.edcs import EdcsBuffers, edcs_parameter_array
from tramdyn.errors import InputError

DT = 1e-3  #: a coarser step than the engine's keeps the pure-Python (NUMBA_DISABLE_JIT) runs quick
THRESHOLD = 4000.0
CURVE_SPEED_DIFFERENCE = 0.45  #: rad/s, IRW pair at 36 km/h on R = 100 m


def run(params, duration, torque_difference, speed_difference, n_bogies=1, active=True,
        max_events=16):
    """Drive the logic with signals f(t, authority[nb]) -> array[nb] evaluated after each step
    with the authorities that held during it. Returns (times, authority[n, nb], buffers)."""
    dt = params[edcs.C_TIME_STEP]
    buffers = EdcsBuffers.allocate(params, n_bogies, max_events=max_events, active=active)
    trailing = np.array([[2 * b, 2 * b + 1] for b in range(n_bogies)])
    axle_bogie = np.repeat(np.arange(n_bogies), 2)
    axle_authority = np.ones(2 * n_bogies) if active else np.zeros(2 * n_bogies)
    torque = np.zeros(2 * n_bogies)
    speed = np.full(2 * n_bogies, 30.0)
    n = int(round(duration / dt))
    times = np.arange(1, n + 1) * dt
    authority = np.zeros((n, n_bogies))
    for k, t in enumerate(times):
        held = axle_authority[::2].copy()
        torque[1::2] = torque_difference(t, held)
        speed[0::2] = 30.0 + speed_difference(t, held)
        buffers.update(t, torque, speed, trailing, axle_bogie, axle_authority)
        assert np.array_equal(axle_authority[0::2], axle_authority[1::2])
        authority[k] = axle_authority[::2]
    return times, authority, buffers


def paper(dt=DT, **changes):
    return edcs_parameter_array(dt, **changes)


def curve(start, end, value):
    """A signal that is ``value`` in [start, end) and 0 elsewhere."""
    def signal(t, held):
        return np.full(held.shape, value if start - 1e-9 <= t < end - 1e-9 else 0.0)
    return signal


def shaft_torque(start, end, demand=4400.0):
    """Reference-torque difference of an ESCS in a curve: the saturated difference, scaled by
    the authority (no shaft, no difference)."""
    def signal(t, held):
        inside = start - 1e-9 <= t < end - 1e-9
        return held * (demand if inside else 300.0)
    return signal


def irw_speed(start, end, value=CURVE_SPEED_DIFFERENCE):
    """Trailing wheels' speed difference: held together by the shaft, the kinematic difference
    of the curve without it."""
    def signal(t, held):
        inside = start - 1e-9 <= t < end - 1e-9
        return (1.0 - held) * (value if inside else 0.0)
    return signal


def first_time(times, condition):
    index = np.flatnonzero(condition)
    return times[index[0]] if index.size else None


# ----------------------------------------------------------------------------------------------
# switch-off
# ----------------------------------------------------------------------------------------------
def test_crossings_shorter_than_the_hold_time_do_not_switch():
    def pulses(t, held):  # above for 0.49 s, below for 0.11 s, repeated
        return np.full(held.shape, 5000.0 if (t % 0.6) < 0.49 else 1000.0)

    times, authority, buffers = run(paper(), 6.0, pulses, curve(0, 0, 0.0))
    assert buffers.events() == []
    assert np.all(authority == 1.0)


def test_hold_time_is_honoured_to_one_step():
    """Above at the updates t0 ... t0 + 0.5 - dt: no switch; one update more: switch at exactly
    t0 + 0.5."""
    short = run(paper(), 3.0, curve(1.0, 1.5, 5000.0), curve(0, 0, 0.0))[2]
    assert short.events() == []
    long = run(paper(), 3.0, curve(1.0, 1.5 + DT, 5000.0), curve(0, 0, 0.0))[2]
    (t_off, bogie, kind), = long.events()
    assert (bogie, kind) == (0, "off")
    assert t_off == pytest.approx(1.5, abs=1e-9)


def test_threshold_is_strict_and_honoured():
    at = run(paper(), 2.0, curve(0.5, 2.0, THRESHOLD), curve(0, 0, 0.0))[2]
    assert at.events() == []
    above = run(paper(), 2.0, curve(0.5, 2.0, THRESHOLD * (1 + 1e-9)), curve(0, 0, 0.0))[2]
    assert [e[2] for e in above.events()] == ["off"]


@pytest.mark.parametrize("dt", [DT, ENGINE_STEP])
def test_switch_off_half_a_second_after_the_start_and_ramp_within_0_1_s(dt):
    times, authority, buffers = run(paper(dt), 2.5, shaft_torque(1.0, 10.0),
                                    irw_speed(1.0, 10.0))
    (t_off, _, kind), = buffers.events()
    assert kind == "off"
    assert t_off == pytest.approx(1.5, abs=0.5 * dt)
    a = authority[:, 0]
    assert np.all(a[times < t_off - 1e-9] == 1.0)
    t_zero = first_time(times, a == 0.0)
    assert t_zero == pytest.approx(t_off + 0.1, abs=0.5 * dt)
    ramp = (times >= t_off - 1e-9) & (times < t_zero - 1e-9)
    np.testing.assert_allclose(a[ramp], 1.0 - (times[ramp] - t_off) / 0.1, atol=1e-9)
    assert np.all(np.diff(a) <= 0.0)
    assert np.all(a[times >= t_zero - 1e-9] == 0.0)


def test_no_chattering_at_the_switch_off():
    """An ESCS-like torque difference (it vanishes with the authority) and IRW speeds that the
    shaft held together before the switch-off: one event, no switching back in the curve."""
    times, authority, buffers = run(paper(), 8.0, shaft_torque(1.0, 20.0), irw_speed(1.0, 20.0))
    assert [e[2] for e in buffers.events()] == ["off"]
    assert np.all(authority[times > 1.6 + 1e-9, 0] == 0.0)
    state = buffers.state[0]
    assert state[edcs.S_MODE] == edcs.MODE_OFF
    assert state[edcs.S_AVERAGE] == pytest.approx(CURVE_SPEED_DIFFERENCE)


# ----------------------------------------------------------------------------------------------
# switch-on
# ----------------------------------------------------------------------------------------------
def expected_switch_on(times, samples, start_index, window_samples, threshold):
    """First update at which the mean of the last N samples (taken from start_index on) is
    below the threshold in magnitude: the moving average written out with a cumulative sum."""
    taken = samples[start_index:]
    csum = np.concatenate([[0.0], np.cumsum(taken)])
    means = (csum[window_samples:] - csum[:-window_samples]) / window_samples
    below = np.flatnonzero(np.abs(means) < threshold)
    return times[start_index + window_samples - 1 + below[0]]


def test_switch_on_when_the_moving_average_falls_below_the_threshold():
    """Curve from 1 s to 6 s: off at 1.5 s, zero authority from 1.6 s, the trailing pair's
    difference 0.45 rad/s until 6 s and 0 after: the 2 s average falls below 0.05 rad/s after
    8/9 of a window (7.778 s); authority back to 1 within 0.1 s."""
    times, authority, buffers = run(paper(), 10.0, shaft_torque(1.0, 6.0), irw_speed(1.0, 6.0))
    events = buffers.events()
    assert [e[2] for e in events] == ["off", "on"]
    t_on = events[1][0]
    samples = np.where(times < 6.0 - 1e-9, CURVE_SPEED_DIFFERENCE, 0.0)
    start = int(np.flatnonzero(authority[:, 0] == 0.0)[0]) + 1  # the update after a = 0
    assert t_on == pytest.approx(expected_switch_on(times, samples, start, 2000, 0.05),
                                 abs=1e-9)
    assert t_on == pytest.approx(6.0 + 2.0 * 8.0 / 9.0, abs=1.5 * DT)
    a = authority[:, 0]
    assert first_time(times, (times > t_on) & (a == 1.0)) == pytest.approx(t_on + 0.1,
                                                                           abs=0.5 * DT)
    assert np.all(a[times > t_on + 0.1 + 1e-9] == 1.0)


def test_the_window_must_fill_after_the_switch_off():
    """A speed difference that is large only before the shaft is fully off and 0 after: the
    shaft comes back exactly one window after the authority reached 0, not earlier (that would
    use samples from after switch-off only partly) and not later (that would use the values
    from before)."""
    def speed(t, held):
        return np.where(held > 0.0, 1.0, 0.0)

    times, authority, buffers = run(paper(), 5.0, shaft_torque(1.0, 20.0), speed)
    t_on = buffers.events()[1][0]
    t_zero = first_time(times, authority[:, 0] == 0.0)
    assert t_on == pytest.approx(t_zero + 2.0, abs=1e-9)


@pytest.mark.parametrize("dt", [DT, ENGINE_STEP])
def test_switch_on_time_to_one_step_at_the_engine_step(dt):
    # (the torque demand goes on: 4.0 s stops before the shaft would switch off again)
    times, authority, buffers = run(paper(dt), 4.0, shaft_torque(1.0, 20.0),
                                    curve(0, 0, 0.0))
    t_off, t_on = (e[0] for e in buffers.events())
    assert t_off == pytest.approx(1.5, abs=0.5 * dt)
    assert t_on == pytest.approx(t_off + 0.1 + 2.0, abs=0.5 * dt)


def test_signed_and_absolute_averages():
    """Speed noise of +-0.2 rad/s around 0: its signed average is ~0 (switch on when the window
    is full); the average of |dw| is 0.2 > 0.05 (stays off)."""
    def noise(t, held):
        return np.full(held.shape, 0.2 if int(round(t / DT)) % 2 else -0.2)

    signed = run(paper(), 4.0, shaft_torque(1.0, 20.0), noise)[2]
    assert [e[2] for e in signed.events()] == ["off", "on"]
    absolute = run(paper(average="absolute"), 4.0, shaft_torque(1.0, 20.0), noise)[2]
    assert [e[2] for e in absolute.events()] == ["off"]
    assert absolute.state[0, edcs.S_AVERAGE] == pytest.approx(0.2)


# ----------------------------------------------------------------------------------------------
# the improved switch-on: below the threshold for tangent_time (tangent_window average)
# ----------------------------------------------------------------------------------------------
def improved(dt=DT, **changes):
    return edcs_parameter_array(dt, criterion="improved", **changes)


@pytest.mark.parametrize("dt", [DT, ENGINE_STEP])
@pytest.mark.parametrize("tangent_time", [0.0, 1.3, 2.7])
def test_improved_switch_on_waits_tangent_time_to_one_step(dt, tangent_time):
    """Curve 1-4 s: the paper's rule with the same 0.5 s window switches on at the first update
    below the threshold (t_b); the improved one exactly tangent_time later."""
    window = 0.5
    reference = run(paper(dt, average_window=window), 10.0, shaft_torque(1.0, 4.0),
                    irw_speed(1.0, 4.0))[2]
    t_b = reference.events()[1][0]
    # the 0.5 s average of 0.45 rad/s falls below 0.05 after 8/9 of the window
    assert t_b == pytest.approx(4.0 + window * 8.0 / 9.0, abs=1.5 * dt)
    buffers = run(improved(dt, tangent_window=window, tangent_time=tangent_time), 10.0,
                  shaft_torque(1.0, 4.0), irw_speed(1.0, 4.0))[2]
    assert [e[2] for e in buffers.events()] == ["off", "on"]
    assert buffers.events()[1][0] == pytest.approx(t_b + tangent_time, abs=0.5 * dt)


def test_improved_a_rise_above_the_threshold_restarts_the_wait():
    """After the curve (1-4 s) a bump of 0.3 rad/s from 5.0 to 5.2 s, during the wait: the wait
    restarts once the short average is below the threshold again."""
    bump = curve(5.0, 5.2, 0.3)

    def speed(t, held):
        return irw_speed(1.0, 4.0)(t, held) + (1.0 - held) * bump(t, held)

    buffers = run(improved(), 12.0, shaft_torque(1.0, 4.0), speed)[2]
    t_on = buffers.events()[1][0]
    # the window [t - 0.5, t] holds (5.2 - (t - 0.5)) s of the bump from t = 5.2 on: its
    # average 0.3 x that / 0.5 is below 0.05 again from t = 5.7 - 0.5 x 0.05 / 0.3
    back_below = 5.2 + 0.5 - 0.5 * 0.05 / 0.3
    assert t_on == pytest.approx(back_below + 2.7, abs=1.5 * DT)
    without_bump = run(improved(), 12.0, shaft_torque(1.0, 4.0), irw_speed(1.0, 4.0))[2]
    assert without_bump.events()[1][0] < 5.0 + 2.7  # the wait was under way at the bump


def s_curve(t, held):
    """A reverse curve without a tangent: +0.45 rad/s from 1 to 4 s, -0.45 from 4 to 7 s."""
    value = 0.45 if 1.0 <= t < 4.0 else (-0.45 if 4.0 <= t < 7.0 else 0.0)
    return (1.0 - held) * np.full(held.shape, value)


def test_improved_stays_off_through_the_sign_change_of_an_s_curve():
    """The paper's signed 2 s average passes through 0 about 1 s after the sign change: the
    shaft comes on in the middle of the S-curve and off again 0.5 s later; the improved rule
    stays off until tangent_time after the short average settles behind the second curve."""
    paper_events = run(paper(), 14.0, shaft_torque(1.0, 7.0), s_curve)[2].events()
    assert [e[2] for e in paper_events] == ["off", "on", "off", "on"]
    assert 4.8 < paper_events[1][0] < 5.1
    buffers = run(improved(), 14.0, shaft_torque(1.0, 7.0), s_curve)[2]
    assert [e[2] for e in buffers.events()] == ["off", "on"]
    assert buffers.events()[1][0] == pytest.approx(7.0 + 0.5 * 8.0 / 9.0 + 2.7, abs=1.5 * DT)


@pytest.mark.parametrize("rule", ["improved", "tolerant"])
@pytest.mark.parametrize("gap, stays_off", [(2.0, True), (2.6, True), (3.2, False)])
def test_improved_and_tolerant_bridge_tangents_shorter_than_their_delay(gap, stays_off, rule):
    """Two curves (1-4 s, then from 4 + gap for 3 s) with a tangent of ``gap`` between: the
    improved rule's delay after an exit (and the tolerant one's, without excursions) is
    0.5 x 8/9 + 2.7 = 3.14 s, so it stays off through shorter tangents and switches
    between the curves on longer ones."""
    second = 4.0 + gap

    def torque(t, held):
        inside = (1.0 <= t < 4.0) or (second <= t < second + 3.0)
        return held * (4400.0 if inside else 300.0)

    def speed(t, held):
        inside = (1.0 <= t < 4.0) or (second <= t < second + 3.0)
        return (1.0 - held) * (0.45 if inside else 0.0)

    buffers = run(edcs_parameter_array(DT, criterion=rule), second + 8.0, torque, speed)[2]
    kinds = [e[2] for e in buffers.events()]
    assert kinds == (["off", "on"] if stays_off else ["off", "on", "off", "on"])


# ----------------------------------------------------------------------------------------------
# the tolerant switch-on: improved, but an excursion shorter than the window is ignored
# ----------------------------------------------------------------------------------------------
def tolerant(dt=DT, **changes):
    return edcs_parameter_array(dt, criterion="tolerant", **changes)


@pytest.mark.parametrize("dt", [DT, ENGINE_STEP])
@pytest.mark.parametrize("tangent_time", [0.0, 1.3, 2.7])
def test_tolerant_without_excursions_is_the_improved_rule_to_one_step(dt, tangent_time):
    on = [run(rule(dt, tangent_time=tangent_time), 10.0, shaft_torque(1.0, 4.0),
              irw_speed(1.0, 4.0))[2].events()[1][0] for rule in (improved, tolerant)]
    assert on[1] == pytest.approx(on[0], abs=0.5 * dt)
    assert on[1] == pytest.approx(4.0 + 0.5 * 8.0 / 9.0 + tangent_time, abs=1.5 * dt)


def bumped(start, end):
    bump = curve(start, end, 0.3)

    def speed(t, held):
        return irw_speed(1.0, 4.0)(t, held) + (1.0 - held) * bump(t, held)

    return speed


def test_tolerant_a_brief_excursion_neither_counts_nor_restarts():
    """A bump of 0.3 rad/s from 5.0 to 5.1 s during the wait: the 0.5 s average holds 0.6 x
    (overlap of the window with the bump), above 0.05 from 5.0 + 0.5/6 to 5.6 - 0.5/6: an
    excursion of 0.4333 s, shorter than the window. Improved restarts its wait; tolerant goes
    on and switches on that excursion later than without the bump."""
    without = run(tolerant(), 12.0, shaft_torque(1.0, 4.0), irw_speed(1.0, 4.0))[2].events()[1][0]
    t_on = run(tolerant(), 12.0, shaft_torque(1.0, 4.0), bumped(5.0, 5.1))[2].events()[1][0]
    excursion = 0.6 - 2.0 * 0.5 / 6.0
    assert t_on == pytest.approx(without + excursion, abs=1.5 * DT)
    restarted = run(improved(), 12.0, shaft_torque(1.0, 4.0), bumped(5.0, 5.1))[2].events()[1][0]
    assert restarted == pytest.approx(5.6 - 0.5 / 6.0 + 2.7, abs=1.5 * DT)


def test_tolerant_an_excursion_of_one_window_restarts_the_wait():
    """The bump from 5.0 to 5.2 s: the average is above 0.05 from 5.0833 to 5.6167 s (0.533 s,
    longer than the 0.5 s window): the stretch breaks, as in improved."""
    t_on = run(tolerant(), 12.0, shaft_torque(1.0, 4.0), bumped(5.0, 5.2))[2].events()[1][0]
    assert t_on == pytest.approx(5.7 - 0.5 / 6.0 + 2.7, abs=1.5 * DT)


def test_tolerant_stays_off_through_the_sign_change_of_an_s_curve():
    buffers = run(tolerant(), 14.0, shaft_torque(1.0, 7.0), s_curve)[2]
    assert [e[2] for e in buffers.events()] == ["off", "on"]
    assert buffers.events()[1][0] == pytest.approx(7.0 + 0.5 * 8.0 / 9.0 + 2.7, abs=1.5 * DT)


# ----------------------------------------------------------------------------------------------
# ramps, modes, events
# ----------------------------------------------------------------------------------------------
def test_smooth_mode_ramps_at_the_configured_rate():
    params = paper(switching="smooth", ramp_rate=2.0)
    times, authority, buffers = run(params, 6.0, shaft_torque(1.0, 3.0), irw_speed(1.0, 3.0))
    t_off, t_on = (e[0] for e in buffers.events())
    a = authority[:, 0]
    down = (times >= t_off) & (times <= t_off + 0.5 + 1e-9)
    np.testing.assert_allclose(a[down], np.clip(1.0 - 2.0 * (times[down] - t_off), 0, 1),
                               atol=1e-9)
    assert first_time(times, a == 0.0) == pytest.approx(t_off + 0.5, abs=0.5 * DT)
    up = (times >= t_on) & (times <= t_on + 0.5 + 1e-9)
    np.testing.assert_allclose(a[up], np.clip(2.0 * (times[up] - t_on), 0, 1), atol=1e-9)
    assert first_time(times, (times > t_on) & (a == 1.0)) == pytest.approx(t_on + 0.5,
                                                                           abs=0.5 * DT)


def test_instantaneous_switching():
    params = paper(switch_off_time=0.0, switch_on_time=0.0)
    times, authority, buffers = run(params, 3.9, shaft_torque(1.0, 20.0), curve(0, 0, 0.0))
    t_off, t_on = (e[0] for e in buffers.events())
    a = authority[:, 0]
    assert a[np.flatnonzero(times == t_off)[0]] == 0.0
    assert a[np.flatnonzero(times == t_off)[0] - 1] == 1.0
    assert t_on == pytest.approx(t_off + 2.0, abs=1e-9)
    assert a[np.flatnonzero(times == t_on)[0]] == 1.0


def test_events_of_several_bogies_and_the_overflow_counter():
    """Bogie 0 enters its curve at 1 s, bogie 1 at 2 s (it follows); both leave at 4 s."""
    def torque(t, held):
        return held * np.array([4400.0 if 1.0 <= t < 4.0 else 0.0,
                                4400.0 if 2.0 <= t < 4.0 else 0.0])

    def speed(t, held):
        return (1.0 - held) * np.array([0.45 if t < 4.0 else 0.0, 0.45 if t < 4.0 else 0.0])

    times, authority, buffers = run(paper(), 8.0, torque, speed, n_bogies=2)
    events = buffers.events()
    assert [(b, k) for _, b, k in events] == [(0, "off"), (1, "off"), (0, "on"), (1, "on")]
    assert [t for t, _, _ in events[:2]] == pytest.approx([1.5, 2.5], abs=1e-9)
    assert not buffers.overflowed
    small = run(paper(), 8.0, torque, speed, n_bogies=2, max_events=2)[2]
    assert small.event_count[0] == 4 and small.overflowed
    assert small.events() == events[:2]


def test_starting_with_the_shaft_off():
    times, authority, buffers = run(paper(), 3.0, curve(0, 0, 0.0), curve(0, 0, 0.0),
                                    active=False)
    (t_on, _, kind), = buffers.events()
    assert kind == "on" and t_on == pytest.approx(2.0, abs=1e-9)


# ----------------------------------------------------------------------------------------------
# the kernel against a slow reference
# ----------------------------------------------------------------------------------------------
class SlowEdcs:
    """The state machine of the module docstring with Python lists and np.mean."""

    def __init__(self, params):
        self.p = params
        self.mode, self.a, self.since = "on", 1.0, None
        self.below_since = None
        self.below_count, self.rise_since = 0, None
        self.samples: list[float] = []
        self.events: list[tuple[float, str]] = []

    def update(self, t, torque_difference, speed_difference):
        p, dt = self.p, self.p[edcs.C_TIME_STEP]
        n = int(p[edcs.C_WINDOW_SAMPLES])
        if self.mode == "on":
            if torque_difference > p[edcs.C_TORQUE_THRESHOLD]:
                self.since = t if self.since is None else self.since
                if t - self.since >= p[edcs.C_HOLD_TIME] - dt / 2:
                    self.mode, self.t0, self.a0, self.since = "down", t, self.a, None
                    self.events.append((t, "off"))
            else:
                self.since = None
        elif self.mode == "off":
            value = abs(speed_difference) if p[edcs.C_ABSOLUTE] else speed_difference
            self.samples.append(value)
            below = len(self.samples) >= n and abs(np.mean(self.samples[-n:])) < p[
                edcs.C_SPEED_THRESHOLD]
            if p[edcs.C_CRITERION] == 1.0:  # improved: below for tangent_time
                if not below:
                    self.below_since = None
                else:
                    self.below_since = t if self.below_since is None else self.below_since
                    below = t - self.below_since >= p[edcs.C_TANGENT_TIME] - dt / 2
            elif p[edcs.C_CRITERION] == 2.0:  # tolerant: below-updates counted, short rises skipped
                if below:
                    self.below_count = 0 if self.below_since is None else self.below_count + 1
                    self.below_since = t if self.below_since is None else self.below_since
                    self.rise_since = None
                    below = self.below_count * dt >= p[edcs.C_TANGENT_TIME] - dt / 2
                elif self.below_since is not None:
                    self.rise_since = t if self.rise_since is None else self.rise_since
                    if t - self.rise_since >= n * dt - dt / 2:
                        self.below_since, self.rise_since = None, None
            if below:
                self.mode, self.t0, self.a0, self.below_since = "up", t, self.a, None
                self.rise_since = None
                self.events.append((t, "on"))
        if self.mode == "down":
            rate = p[edcs.C_OFF_RATE]
            if t - self.t0 >= self.a0 / rate - dt / 2:
                self.mode, self.a, self.samples, self.below_since = "off", 0.0, [], None
                self.rise_since = None
            else:
                self.a = self.a0 - rate * (t - self.t0)
        elif self.mode == "up":
            rate = p[edcs.C_ON_RATE]
            if t - self.t0 >= (1.0 - self.a0) / rate - dt / 2:
                self.mode, self.a = "on", 1.0
            else:
                self.a = self.a0 + rate * (t - self.t0)
        return self.a


@pytest.mark.parametrize("switching, criterion", [("step", "paper"), ("smooth", "paper"),
                                                  ("step", "improved"), ("step", "tolerant")])
def test_kernel_matches_the_slow_reference(switching, criterion):
    """Random torque demand (crossing the threshold in bursts of random length) and a noisy
    speed difference, 20 s: the same authority at every update and the same events."""
    rng = np.random.default_rng(7)
    params = paper(switching=switching, ramp_rate=3.0, average_window=0.5,
                   criterion=criterion, tangent_window=0.5, tangent_time=0.6)
    n = 20000
    bursts = np.repeat(rng.uniform(2000, 6000, n // 1000), 1000)  # 1 s blocks
    demand = bursts + rng.normal(0, 300, n)
    curve_part = np.repeat(rng.uniform(0, 1, n // 1000) < 0.5, 1000) * 0.3
    noise = rng.normal(0, 0.03, n)
    if criterion == "tolerant":
        # 0.1 s blocks of 0.08 rad/s: the 0.5 s average wanders across the threshold in brief
        # and longer excursions, which tolerant and improved treat differently
        noise = noise + np.repeat(rng.normal(0, 0.08, n // 100), 100)
    slow = SlowEdcs(params)
    k_of = {}

    def torque(t, held):
        k = int(round(t / DT)) - 1
        k_of["k"] = k
        return held * demand[k]

    def speed(t, held):
        k = k_of["k"]
        return (1.0 - held) * curve_part[k] + noise[k]

    times, authority, buffers = run(params, n * DT, torque, speed, max_events=1000)
    reference = np.zeros(n)
    held = 1.0
    for k, t in enumerate(times):
        reference[k] = slow.update(t, held * demand[k], (1.0 - held) * curve_part[k] + noise[k])
        held = reference[k]
    np.testing.assert_allclose(authority[:, 0], reference, atol=1e-9)
    got = [(t, kind) for t, _, kind in buffers.events()]
    assert len(got) == len(slow.events) >= 6
    assert [k for _, k in got] == [k for _, k in slow.events]
    np.testing.assert_allclose([t for t, _ in got], [t for t, _ in slow.events], atol=1e-9)


def test_running_sum_stays_exact_over_long_runs():
    """Many windows of a speed difference with a large mean: the running sum equals the exact
    sum of the buffer (re-summed at every wrap)."""
    params = paper(average_window=0.05)

    def speed(t, held):
        return np.full(held.shape, 1e3 + np.sin(123.0 * t))

    buffers = run(params, 5.0, shaft_torque(0.1, 100.0), speed)[2]
    state, ring = buffers.state[0], buffers.ring[0]
    assert state[edcs.S_COUNT] == ring.size
    assert state[edcs.S_SUM] == pytest.approx(ring.sum(), rel=1e-14)


# ----------------------------------------------------------------------------------------------
# bad input
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("key, value", [
    ("torque_threshold", -4000.0), ("torque_threshold", 0.0), ("hold_time", -0.5),
    ("switch_off_time", -0.1), ("switch_on_time", -1.0), ("average_window", 0.0),
    ("speed_threshold", -0.05), ("ramp_rate", 0.0), ("switching", "fast"),
    ("average", "median"), ("torque_threshold", float("nan")), ("criterion", "fast"),
    ("tangent_window", 0.0), ("tangent_time", -1.0),
])
def test_bad_parameters_are_refused(key, value):
    with pytest.raises(InputError) as info:
        edcs_parameter_array(DT, **{key: value})
    assert info.value.field == f"edcs.{key}"


def test_bad_step_and_buffers_are_refused():
    with pytest.raises(InputError):
        edcs_parameter_array(0.0)
    with pytest.raises(InputError):
        edcs_parameter_array(DT, average_window=1e-5)
    with pytest.raises(InputError):
        EdcsBuffers.allocate(paper(), 0)
