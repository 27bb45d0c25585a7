"""Zones of a wheel profile: where the tread ends and the flange begins.

Every wheel profile carries ``tread_start_y``, the tread/flange boundary. It names the part of
the wheel a contact patch lies on (reports, the flange-contact onset, the flange clearance of
a set-up); the contact search itself finds patches as the separate valleys of the gap wherever
they are (``tramdyn.contact.geometry``). It belongs on the *gap ridge* between the two contact
valleys at the moment the contact point jumps from the tread to the flange root: there the
wheel is farthest from the rail between the two patches, so each patch gets one name.

Built-in wheels set it explicitly (S1002: the joint of its tread and root pieces; the tram
wheels: the middle of the root arc); for other wheels (files) the default rule below is applied:
going from the taping line towards the flange, the first point where the profile slope dz/dy
reaches :data:`DEFAULT_TREAD_START_SLOPE` = 0.2 (11.3°). Measured (docs/validation/profiles.md,
rigid single wheel, no roll): S1002 on UIC60 1:40 jumps from S = -17.6 to -28.6 mm with the
ridge at -25.1 mm (1:20: -16.1 -> -31.0, ridge -26.2), the rule gives -23.8 mm; the new tram
wheel (root R10) on the 60R2-like rail jumps from the tread at -21.2 mm straight onto the flank
at -32.9 mm with the ridge at -29.9 mm, the rule gives -24.8 mm (between the two, but at the
root's tread end). Tread contacts (slopes up to ~0.1 on inclined rails) stay clear of it. A
steeper threshold does not work for S1002: slope 0.5 (26.6°) lands on the root valley itself
(-31.8 mm), so root contacts right after the jump would count as tread contacts.
"""

from __future__ import annotations

import numpy as np

#: Slope dz/dy [-] at which the default rule puts the tread/flange boundary (11.3°).
DEFAULT_TREAD_START_SLOPE = 0.2


def default_tread_start_y(
    y: np.ndarray, z: np.ndarray, slope: float = DEFAULT_TREAD_START_SLOPE
) -> float | None:
    """Tread/flange boundary [m] of canonical wheel points, or None for a wheel with no flange.

    Among the segments between the flange tip (lowest point on the flange side, y < 0) and the
    taping line (y = 0), the one nearest to the taping line whose slope reaches ``slope``; its
    end towards the taping line is returned.
    """
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    flange_side = y < 0.0
    if not np.any(flange_side):
        return None
    i_tip = int(np.flatnonzero(flange_side)[np.argmin(z[flange_side])])
    dy = np.diff(y)
    dz = np.diff(z)
    # a vertical segment (dy = 0) going up counts as infinitely steep
    steep = (dz >= slope * dy) & (dz > 0)
    index = np.arange(dy.size)
    candidates = np.flatnonzero(steep & (index >= i_tip) & (y[1:] <= 0.0))
    if candidates.size == 0:
        return None
    return float(y[candidates[-1] + 1])
