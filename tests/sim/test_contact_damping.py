"""Normal contact damping on the engine: the ring-down of a flange impact.

Module-a entering R 25 m (no transition) at 5 m/s: the leading axle's outer flange strikes the
rail at about 0.5 s. Without damping in the contact the impact leaves the axle rattling between
its Hertz contacts, decaying only through the integrator (and, with the yaw-aware contact of
issue 15, growing into repeated impacts of the first one's size).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario


def curve_entry(damping_ratio: float | None = None):
    """module-a, tare, entering R 25 m (no transition) at 5 m/s: the leading axle's outer
    flange strikes the rail at about 0.5 s. ``damping_ratio``: the contact's (None: the
    parameter set's)."""
    scenario = load_scenario(
        "curve",
        [
            "vehicle.name=module-a",
            "vehicle.load=tare",
            "duration=1.2",
            "speed=5.0",
            "track.approach=2.0",
            "track.curve.radius=25.0",
            "solver.output_rate=2000",
        ],
    )
    sim = build_simulation(scenario)
    if damping_ratio is not None:
        vehicle = dataclasses.replace(sim.vehicle, contact_damping_ratio=damping_ratio)
        sim = dataclasses.replace(sim, vehicle=vehicle)
    return sim.run()


def ring_down(time: np.ndarray, force: np.ndarray) -> tuple[float, float]:
    """(peak of the flange impact [N], range of the force from 0.09 to 0.14 s after it, about
    the 14th to 21st cycle of the contact mode [N])."""
    # the leading outer wheel's flange strikes the rail at about 0.5 s: its largest force
    # before the trailing axle's flange impact (0.7 s) is the impact
    first = time < 0.65
    peak = int(np.argmax(force[first]))
    later = (time >= time[peak] + 0.09) & (time < time[peak] + 0.14)
    return float(force[peak]), float(np.ptp(force[later]))


def outer_ring_down(damping_ratio: float | None) -> tuple[float, float]:
    data = curve_entry(damping_ratio)
    assert data.attrs["status"] == "ok"
    return ring_down(data.time.values, data.lateral_force.sel(wheel="B1A1R").values)


@pytest.mark.slow
def test_flange_impact_rings_down_within_a_few_cycles():
    """Undamped, the leading axle rattles between its flange and tread contacts with impacts
    nearly as large as the first (range 0.1 s later: 63 % of the 112.6 kN impact on this
    version); with the default damping ratio (0.1) the oscillation is gone within about five
    cycles (0.1 s later its range is 3 % of the 101.8 kN impact; 18 % with a ratio of 0.05;
    docs/generated/contact_damping_numbers.md).
    docs/validation/contact_damping.png shows both."""
    peak_undamped, range_undamped = outer_ring_down(0.0)
    peak, later = outer_ring_down(None)
    assert min(peak, peak_undamped) > 10e3  # there is an impact to ring down
    assert range_undamped > 0.5 * peak_undamped  # undamped, it keeps ringing
    assert later < 0.15 * peak
