"""What a wheel-rail pair offers a wheelset on the tread: conicity, steering window, two-point.

From the rigid single-point sweep of a built :class:`~tramdyn.contact.geometry.ContactGeometry`
(roll and height solved, both wheels touching, no yaw):

- the equivalent conicity at given amplitudes (:func:`~tramdyn.contact.geometry.
  equivalent_conicity`, the first-harmonic regression of Δr(y));
- where the rigid contact leaves the tread: the smallest lateral displacement at which a
  contact angle reaches :data:`TREAD_CONTACT_ANGLE` (10°: tread cones and hollows stay below
  8°, flange roots start above 12°), the flank onset (contact angle above 45°) and, for the
  names, the flange-zone onset (``Profile.tread_start_y``);
- the largest rolling-radius difference |Δr| while both contacts are on the tread, and while
  neither is on the flank (tread and root), each with the radius of the curve in which a solid
  axle could roll purely on it, R = 2 e r0 / Δr (e: half the distance between the taping
  lines, REFERENCE.md §5);
- where the contact becomes two-point: lateral displacements at which the flanging wheel has a
  second separate patch (valley of the gap, a slot of the contact tables) within
  :data:`~tramdyn.contact.geometry.PATCH_GAP` of touching, and where both lie on the wheel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tramdyn.contact.geometry import (
    PATCH_GAP,
    Q_CLEARANCE,
    Q_CONTACT_ANGLE,
    Q_WHEEL_Y,
    ContactGeometry,
    equivalent_conicity,
)
from tramdyn.errors import InputError

#: Contact angle [rad] above which a rigid contact is no longer on the tread (10°)
TREAD_CONTACT_ANGLE = float(np.radians(10.0))


@dataclass(frozen=True)
class TwoPoint:
    """A lateral displacement where the flanging (left) wheel touches at two separate places."""

    y: float  #: wheelset lateral displacement [m] (+ towards the left rail)
    wheel_y: tuple[float, ...]  #: wheel-profile y of each patch within PATCH_GAP [m]
    contact_angle: tuple[float, ...]  #: their contact angles [rad]
    clearance: tuple[float, ...]  #: their clearances at the rigid height [m] (one is 0)


@dataclass(frozen=True)
class PairCharacteristics:
    """Tread characteristics of a wheelset on its track (left wheel flanging for y > 0)."""

    conicity: dict[float, float]  #: equivalent conicity by amplitude [m]
    tread_limit: float  #: a contact angle first reaches TREAD_CONTACT_ANGLE at this |y| [m]
    flank_onset: float  #: a contact angle first exceeds 45° at this |y| [m]
    flange_zone_onset: float  #: a contact first passes ``tread_start_y`` at this |y| [m]
    max_tread_delta_r: float  #: largest |Δr| with both contact angles below 10° [m]
    max_root_delta_r: float  #: largest |Δr| with both contact angles at most 45° [m]
    pure_rolling_radius: float  #: 2 e r0 / max_tread_delta_r [m]
    root_pure_rolling_radius: float  #: 2 e r0 / max_root_delta_r [m]
    delta_r_at_flank: float  #: |Δr| where the flank takes the contact [m]
    two_point: tuple[TwoPoint, ...]  #: flanging-side displacements with two patches

    @property
    def two_point_range(self) -> tuple[float, float] | None:
        """Smallest and largest y with two patches on the flanging side, or None."""
        if not self.two_point:
            return None
        return self.two_point[0].y, self.two_point[-1].y


def pair_characteristics(
    geometry: ContactGeometry,
    *,
    amplitudes: tuple[float, ...] = (0.002, 0.003, 0.004),
    lateral_range: float = 0.010,
    step: float = 1e-4,
    fine_step: float = 1e-5,
) -> PairCharacteristics:
    """Characteristics of the pair from the rigid sweep over ±``lateral_range`` [m].

    The sweep runs in ``step`` over the whole range and in ``fine_step`` over ±``step`` around
    the tread limit, where a second patch appears and vanishes within a fraction of a
    millimetre. ``lateral_range`` must lie within the tables' lateral range.
    """
    if not 0 < step <= 1e-3 or not 0 < fine_step <= step:
        raise InputError("sweep step", (step, fine_step), "0 < fine_step <= step <= 1e-3 m")
    if not max(amplitudes) <= lateral_range:
        raise InputError("conicity amplitude", max(amplitudes), "within the lateral range")
    n = int(round(lateral_range / step))
    y = step * np.arange(-n, n + 1)
    sweep = geometry.sweep(y)
    onsets = [sweep.flange_zone_onset(), sweep.flange_contact_onset(),
              sweep.flange_contact_onset(TREAD_CONTACT_ANGLE)]
    if any(value is None for pair in onsets for value in pair):
        raise InputError(
            "lateral range", lateral_range, "wide enough for both flanges to reach their rails"
        )
    onset, flank, tread_limit = (min(pair) for pair in onsets)
    abs_dr = np.abs(sweep.delta_r)
    max_dr = float(np.max(abs_dr[np.abs(y) < tread_limit - 0.5 * step]))
    max_root_dr = float(np.max(abs_dr[np.abs(y) < flank - 0.5 * step]))
    at_flank = float(abs_dr[np.argmin(np.abs(y - flank))])
    e, r0 = geometry.taping_half_distance, geometry.wheelset.nominal_radius
    # two patches on the flanging side: coarse sweep, refined around the tread limit
    fine = tread_limit + fine_step * np.arange(-int(round(step / fine_step)),
                                         int(round(step / fine_step)) + 1)
    candidates_y = np.unique(np.concatenate([y[y > 0], fine[fine > 0]]))
    two: list[TwoPoint] = []
    for y_i in candidates_y:
        left = geometry.rigid(float(y_i)).left
        if left.n_patches < 2:
            continue
        rows = left.candidates[left.candidates[:, Q_CLEARANCE] < PATCH_GAP]
        rows = rows[np.argsort(rows[:, Q_WHEEL_Y])]
        two.append(TwoPoint(
            float(y_i),
            tuple(float(v) for v in rows[:, Q_WHEEL_Y]),
            tuple(float(v) for v in rows[:, Q_CONTACT_ANGLE]),
            tuple(float(v) for v in rows[:, Q_CLEARANCE]),
        ))
    return PairCharacteristics(
        conicity={a: equivalent_conicity(y, sweep.delta_r, a) for a in amplitudes},
        tread_limit=float(tread_limit),
        flank_onset=float(flank),
        flange_zone_onset=float(onset),
        max_tread_delta_r=max_dr,
        max_root_delta_r=max_root_dr,
        pure_rolling_radius=2 * e * r0 / max_dr if max_dr > 0 else float("inf"),
        root_pure_rolling_radius=2 * e * r0 / max_root_dr if max_root_dr > 0 else float("inf"),
        delta_r_at_flank=at_flank,
        two_point=tuple(two),
    )
