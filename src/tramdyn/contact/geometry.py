"""Wheel–rail contact geometry, computed once before a run and read from tables at each step.

This is the paper's "preliminary geometrical analysis, performed once for all before the
numerical simulation" (Barbera et al. 2014, section 3.1).

How it works
------------
One wheel over its rail is a 2-D problem in the rail's cross-section: a yawed wheel enters
through its envelope profile (see *Decisions* below). In the rail's canonical coordinates (y towards
the field side, z up, origin at the gauge point) the wheel profile is placed with its taping
point at lateral position ``u`` and tilted by ``tilt`` (counter-clockwise in the canonical
(y, z) plane, about the taping point). For every node of a (u, tilt, |yaw|) grid:

1. the rigid contact height ``h0``: the taping-point height at which the wheel just touches the
   rail (the lowest vertical gap is zero);
2. with the wheel at ``h0``, the signed *normal* distance of each wheel point to the rail
   (closest-point projection, so steep flanks and the vertical guard of a grooved rail are
   measured correctly): the gap function along the wheel profile;
3. the patches: the separate valleys (local minima) of that gap, wherever they lie on the
   wheel. Whether two valleys are separate patches is decided at run time from the actual
   approach (``normal.capped_penetration``): each valley stores its ridge rise towards its
   neighbour (``Q_RIDGE_RISE``) and the share of a joined region it leaves to it
   (``Q_RIDGE_SHARE``); only valleys whose ridge rises less than ``MERGE_RIDGE`` (10 µm)
   above the higher floor are merged here, into their deeper neighbour. Up to ``N_SLOTS`` = 4
   per wheel; each keeps its slot from table node to node (matched to the neighbouring
   node's patch whose region centre lies nearest on the wheel), so the tables blend
   a patch only with itself, and a patch that appears or vanishes does so through its
   clearance growing to ``FAR_CLEARANCE``. The rigid single-point contact *jumps* between
   slots where the geometry does (tread -> flange root);
4. per patch: its clearance ``d`` (0 for the rigid contact, > 0 for the others), contact
   angle, rolling radius, lateral positions on wheel and rail and the principal curvatures of
   wheel and rail there.

At run time the patch penetration for a wheel whose taping point is at height ``h`` is
``delta = (h0 - h) cos(contact_angle) - d`` (first order in the elastic approach h0 - h, which
is tens of micrometres), every candidate with ``delta > 0`` is a Hertzian patch (multi-Hertzian
contact, Piotrowski & Kik), and all quantities come from trilinear interpolation on the even
(u, tilt, |yaw|) grid (:func:`lookup`).

The rigid single-point solution of a wheelset (:func:`rigid_wheelset`) solves the roll and the
vertical position for which both wheels touch, and gives Δr(y), the contact-angle difference
and, from Δr, the equivalent conicity (:func:`equivalent_conicity`).

Decisions
---------
- A yaw dimension: the angle of attack shifts the flange contact ahead of the axle (lead
  r tan(γ) tan(ψ): 17 mm on the S1002 flank at γ 66°, ψ 15.6 mrad) and changes the gap; the
  tables are built for the yawed wheel's envelope profile (``yawed_envelope``) over |yaw| in
  [0, yaw_range] and store the lead (``Q_LEAD``), which the engine and the quasi-static case
  use as the contact point's longitudinal position. Chosen over a run-time correction of the
  contact point because the lead changes the gap non-linearly where the contact jumps
  (tread -> gauge corner), which a correction of one tabulated point cannot follow; the cost
  is a 7x larger table.
- The roll is a table dimension (tilt of each wheel relative to its rail: wheelset roll,
  cross-level and cant deficiency all enter through it) so the axle may carry its own roll.
- Four slots per wheel, filled by the separate valleys of the gap (no fixed profile zones):
  tread + flange two-point contact, a gauge-corner or second tread patch, the flange back on a
  guard. ``Profile.tread_start_y`` and the flange tip only *name* the part of the wheel a
  patch lies on (reports, the flange-contact onset).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from tramdyn.errors import ComputationError, InputError
from tramdyn.kernel import kernel
from tramdyn.profiles.base import Profile, ProfileSamples
from tramdyn.profiles.zones import default_tread_start_y

#: Slots (patch candidates) per wheel: each holds one separate valley of the gap, the same
#: valley from table node to node (see :func:`_assign_slots`). Four: tread + flange two-point
#: contact, a gauge-corner or root patch between them, and the flange back on a guard.
N_SLOTS = 4
#: Version of the tables' contents (slots, quantities, dimensions: 3 = valley slots and the
#: yaw dimension with the contact lead; 4 = smooth level factor of the fade, slots also from
#: the tilt neighbour at every yaw node; 5 = no build-time fade: raw clearances, the ridge rise
#: per slot for the run-time merge, build-time merge below MERGE_RIDGE); part of the disk
#: cache's key.
TABLE_FORMAT = 5

# Parts of a wheel profile: they only *name* where on the wheel a patch lies (reports, the
# flange-contact onset); patches themselves are the valleys of the gap wherever they are.
PART_TREAD = 0
PART_FLANGE = 1
PART_BACK = 2
PART_NAMES = ("tread", "flange", "back")

# Quantities stored per slot (index into the table's second axis)
Q_CLEARANCE = 0  #: normal clearance at the rigid contact height [m]
Q_CONTACT_ANGLE = 1  #: contact angle [rad] (rail normal from the vertical, + towards the centre)
Q_ROLLING_RADIUS = 2  #: distance from the axle axis to the contact point [m]
Q_WHEEL_Y = 3  #: lateral position on the wheel profile (canonical, from the taping line) [m]
Q_RAIL_Y = 4  #: lateral position on the rail profile (canonical, from the gauge point) [m]
Q_WHEEL_CURVATURE_X = 5  #: wheel curvature in the rolling direction [1/m], convex +
Q_WHEEL_CURVATURE_Y = 6  #: wheel profile curvature [1/m], convex +
Q_RAIL_CURVATURE_Y = 7  #: rail profile curvature [1/m], convex +
#: contact lead: position of the contact point ahead of the axle's vertical plane, along the
#: wheel's rolling direction (r sin(theta) of the yawed wheel, see ``yawed_envelope``) [m]
Q_LEAD = 8
#: rise of the gap from this valley's floor to its ridge towards the nearest deeper valley (its
#: parent; for the deepest valley: towards its most level child, the valley whose parent it
#: is): beyond a penetration of this rise the approach floods the ridge and the two regions
#: are one (see MERGE_RIDGE, ``normal.capped_penetration``); FAR_CLEARANCE for a valley alone
#: (no ridge to flood), 0 for an empty slot. Interpolated like the other quantities, so the
#: run-time merge is continuous in (u, tilt, yaw) [m]
Q_RIDGE_RISE = 9
#: share of the interpenetration above that ridge that this valley leaves to the other one once
#: the ridge is flooded: 1 for a valley LEVEL_BAND or more above its parent (its patch keeps
#: only its peak above the saddle), 1/2 for two level floors, the complement for the deepest
#: valley towards its most level child (see ``_gap_valleys``); 1 for an empty slot [-]
Q_RIDGE_SHARE = 10
N_QUANTITIES = 11

#: largest |sin(theta)| of the envelope angle of a yawed wheel: wheel points steeper than
#: atan(SIN_LEAD_MAX / tan(yaw)) (86° at 30 mrad) have no silhouette point in the rail's
#: cross-section; they are kept at this angle, so far above the rail (r (1 - cos(theta)) = 6 cm
#: for r = 0.46 m) that they never touch it
SIN_LEAD_MAX = 0.5
#: a candidate farther than this from the rail carries no load (an elastic approach of a
#: millimetre is ten times that of a wheel under twice its static load), so ``lookup``
#: interpolates only its clearance [m]
LOOKUP_FAR_CLEARANCE = 0.001

#: clearance stored for a slot that holds no valley (no possible contact) [m]
FAR_CLEARANCE = 0.02
#: wheel points farther than this above the rail (vertically) are not contact candidates
#: (steep points are, whatever their vertical gap); a valley farther away than this from the
#: rail is not seen, harmless since a clearance of millimetres never carries load [m]
CANDIDATE_GAP = 0.003
#: half width of the lateral window searched for the closest rail point [m]
SEARCH_WINDOW = 0.004
#: stride of the coarse pass of the closest-point search [samples]
COARSE = 6
#: Two valleys of the normal gap are separate patches while their interpenetration regions stay
#: apart, i.e. while the gap between them (their ridge) stands above the approach (multi-Hertz
#: patch search, Pascal & Sauvage, Piotrowski & Kik; CONTACT separates the interpenetration
#: regions). That is decided at run time from the actual approach (``normal.capped_penetration``):
#: each valley stores its rise p to the ridge towards the nearest deeper valley
#: (``Q_RIDGE_RISE``); once the approach floods that ridge, the part of its interpenetration
#: below the ridge belongs to the deeper valley's region, so its own patch keeps a penetration
#: of p (the merge-tree decomposition of the interpenetration: the deeper floor takes the whole
#: depth, the shallower its peak above the saddle). A valley whose rise shrinks to zero
#: therefore lets go of its load continuously, whatever the approach.
#: At build time only the valleys whose ridge rises less than MERGE_RIDGE above the higher
#: floor are merged into their deeper neighbour (lowest rise first): such a ridge is below the
#: approach at every wheel load the model meets (the most conformal patch, A-2.2's gauge
#: corner, has 26 µm at 10 kN, so >= 10 µm above 2.4 kN as the approach grows as N^(2/3): a
#: tenth of the lightest static wheel load of the vehicle sets, tram35 empty, 41.6 t on 16
#: wheels = 25.5 kN), and flat conformal regions (the S1002 tread on UIC60 1:40, its root and
#: flank) are full of such shallow floors, level within micrometres and up to 16 mm apart,
#: whose labels the slot matching cannot keep from node to node, so they would take slots
#: from the patches that carry the load. So that the merge is continuous, a valley keeps less
#: of its own as its ridge sinks from 2 MERGE_RIDGE to MERGE_RIDGE (``_merge_weight``): its
#: stored rise goes to zero and it leaves all above it to its parent, so a valley about to be
#: merged carries nothing. A valley whose ridge rises 10-20 µm is partly faded that way [m]
MERGE_RIDGE = 1e-5
#: depth difference over which two valleys whose ridge is flooded go from sharing the
#: interpenetration above the ridge half and half (floors level) to the deeper one taking it
#: all (smoothstep): the depths of two valleys 12 mm apart change by up to 48 µm between two
#: tilt nodes of the table (4 mrad x 12 mm), so the nodes resolve the change of the shares [m]
LEVEL_BAND = 6e-5
#: depth of the region whose gap-weighted centre matches a valley to its slot (see
#: ``_region_centre``): the former 20 µm merge level, kept for the labelling [m]
REGION_DEPTH = 2e-5
#: A valley keeps the slot of the reference node's valley nearest on the wheel if that lies
#: within this distance: a contact point moves by less than 1 mm on the wheel per 0.1 mm grid
#: step on a curved profile, but the floor of a flat (conformal) region can jump across it:
#: 6 mm on the S1002 flange root, up to 15 mm on its tread on UIC60 1:40 between tilt nodes;
#: the region centre used for matching moves less, and the closest pairs match first [m]
SLOT_MATCH = 0.02
#: stored ridge rise below which a valley counts as weak for the slot matching: its patch takes
#: at most this penetration, i.e. carries at most ~0.1 kN (a stiff tread patch, C_H = 1e11
#: N/m^1.5); a valley that carries load never takes the slot of a weak one at a reference node,
#: which would leave its own slot empty there [m]
WEAK_RISE = 1e-6
#: valleys held while searching, before merging (more only on a very wavy measured profile)
MAX_VALLEYS = 32


# ----------------------------------------------------------------------------------------------
# numba kernels
# ----------------------------------------------------------------------------------------------
# The functions of the table build that Python never calls (only wheel_on_rail, _build_table
# and their steps do) are compiled without a CPython wrapper and without a cache entry of their
# own (the cached callers hold their code): splitting the build into readable steps then costs
# no compile time (CPU time of a first table build with an empty numba cache: 10.5 s before
# the split, 9.9 s after it).
#: for a step that allocates nothing (as ``@kernel``, without numba's runtime)
_table_step = numba.njit(_nrt=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
#: for a step that allocates its work arrays
_table_step_nrt = numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True)


@_table_step
def _rail_height(rail_y, rail_z, y):
    """Rail surface height below lateral position y (linear interpolation; -inf outside)."""
    n = rail_y.size
    if y < rail_y[0] or y > rail_y[n - 1]:
        return -np.inf
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if rail_y[mid] <= y:
            lo = mid
        else:
            hi = mid
    dy = rail_y[hi] - rail_y[lo]
    if dy <= 0.0:
        return max(rail_z[lo], rail_z[hi])
    t = (y - rail_y[lo]) / dy
    return rail_z[lo] + t * (rail_z[hi] - rail_z[lo])


@_table_step
def _lower_bound(values, x):
    """First index i with values[i] >= x (values non-decreasing)."""
    lo, hi = 0, values.size
    while lo < hi:
        mid = (lo + hi) // 2
        if values[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@_table_step
def yawed_envelope(
    wheel_y, wheel_z, wheel_normal_y, wheel_normal_z, yaw, taping_half_distance, nominal_radius, j
):
    """(y, z, lead) of wheel sample j on the envelope of a yawed wheel, in the rail's section.

    A wheel of revolution whose axle is yawed by ``yaw`` (canonical sense: + turns the wheel's
    front towards the field side) over a prismatic rail touches it where the silhouette of the
    wheel, seen along the rail, meets the rail. The circle of the profile point at axle-frame
    lateral y_a = d + y (d = ``taping_half_distance``) with radius r = r0 - z has the point
    (r sin(theta), y_a, -r cos(theta)) (x along the wheel's rolling direction, from the axle
    centre); its outward normal (sin(theta), -r', -cos(theta)), r' = dr/dy, is normal to the
    rail's direction (cos(yaw), -sin(yaw), 0) when

        sin(theta) = -r' tan(yaw)        (r' = n_y / n_z of the profile's outward normal)

    — for a flank of contact angle gamma (tan(gamma) = -r') the lead r sin(theta) =
    r tan(gamma) tan(yaw). Turned by the yaw into the rail's frame, that point projects onto the
    cross-section at lateral y_a cos(yaw) + r sin(theta) sin(yaw) and height -r cos(theta);
    returned relative to the unyawed taping point (y_a = d, height -r0), so the table's u axis
    keeps its meaning: y' = y cos(yaw) - d (1 - cos(yaw)) + r sin(theta) sin(yaw) and
    z' = z + r (1 - cos(theta)). Exact for the yawed wheel alone; the tilt is applied after it
    (the yaw x roll cross terms, both ~0.01 rad, are left out).
    """
    radius = nominal_radius - wheel_z[j]
    nz = wheel_normal_z[j]
    sin_theta = 0.0
    if yaw != 0.0:
        if nz < -1e-9 or nz > 1e-9:
            sin_theta = -(wheel_normal_y[j] / nz) * np.tan(yaw)
        else:
            sin_theta = SIN_LEAD_MAX if wheel_normal_y[j] * yaw < 0.0 else -SIN_LEAD_MAX
        sin_theta = min(max(sin_theta, -SIN_LEAD_MAX), SIN_LEAD_MAX)
    cos_theta = np.sqrt(1.0 - sin_theta * sin_theta)
    lead = radius * sin_theta
    cos_yaw = np.cos(yaw)
    y = wheel_y[j] * cos_yaw - taping_half_distance * (1.0 - cos_yaw) + lead * np.sin(yaw)
    z = wheel_z[j] + radius * (1.0 - cos_theta)
    return y, z, lead


@kernel(entry=True, nrt=True)
def wheel_on_rail(
    u,
    tilt,
    yaw,
    taping_half_distance,
    nominal_radius,
    wheel,
    rail,
    reference,
    reference_centre,
    out,
    centre_out,
):
    """Contact candidates of one wheel over its rail; returns the rigid contact height h0.

    ``u``: lateral position of the wheel's (unyawed) taping point in the rail's canonical
    coordinates [m]; ``tilt``: rotation of the wheel profile about its taping point [rad];
    ``yaw``: yaw of the axle relative to the rail, canonical sense (see ``yawed_envelope``;
    ``taping_half_distance`` d places the wheel on its axle) [rad]. ``wheel`` and ``rail``:
    the canonical samples (rail shifted so that its gauge point is at y = 0) as the tuple
    (y, z, normal_y, normal_z, convex_curvature) of arrays (``_SideModel.kernel_args``).
    ``reference`` (R x N_SLOTS x N_QUANTITIES) and ``reference_centre`` (R x N_SLOTS):
    candidates and region centres of neighbouring table nodes (in order of precedence), whose
    slots the valleys found here keep (all clearances FAR_CLEARANCE: no such node).
    ``out`` (N_SLOTS x N_QUANTITIES) receives the candidates (see the Q_* indices),
    ``centre_out`` (N_SLOTS) the wheel y of the centre of each patch's region (gap within
    REGION_DEPTH of its floor, gap-weighted, as CONTACT's weighted patch centre): it moves
    continuously where the floor of a flat region jumps, so slots are matched by it.

    Steps: place the wheel (:func:`_place_wheel`: rigid contact height), search the normal gap
    (:func:`_normal_gaps`), find the patches (:func:`_gap_valleys`, :func:`_valley_quantities`)
    and put them into their slots (:func:`_assign_slots`), then settle the touching patch at
    zero clearance (:func:`_settle_touching`).
    """
    wheel_y = wheel[0]
    n = wheel_y.size
    Y = np.empty(n)
    Z = np.empty(n)
    vertical_gap = np.empty(n)
    lead = np.empty(n)
    h0 = _place_wheel(
        u, tilt, yaw, taping_half_distance, nominal_radius, wheel, rail, Y, Z, vertical_gap, lead
    )
    distance = np.full(n, np.inf)
    rail_index = np.zeros(n, dtype=np.int64)
    rail_t = np.zeros(n)
    _normal_gaps(tilt, h0, Y, Z, vertical_gap, wheel, rail, distance, rail_index, rail_t)
    # patches: the separate valleys (local minima) of the normal gap along the wheel
    valley_index = np.empty(N_SLOTS, dtype=np.int64)
    valley_rise = np.empty(N_SLOTS)
    valley_share = np.empty(N_SLOTS)
    valley_link = np.empty(N_SLOTS, dtype=np.int64)
    valley_region = np.empty(N_SLOTS)
    n_valleys = _gap_valleys(
        distance, valley_index, valley_rise, valley_share, valley_link, valley_region
    )
    # each valley's quantities, then its slot: the slot that held the nearest valley at the
    # reference node, so that a patch keeps its slot across the table, else a free one
    found = np.empty((N_SLOTS, N_QUANTITIES))
    found_centre = np.empty(N_SLOTS)
    for v in range(n_valleys):
        found_centre[v] = _region_centre(distance, valley_index[v], valley_region[v], wheel_y)
        _valley_quantities(
            valley_index[v],
            valley_rise[v],
            valley_share[v],
            valley_link[v],
            distance,
            rail_index,
            rail_t,
            nominal_radius,
            wheel,
            rail,
            lead,
            found[v],
        )
    _assign_slots(
        found,
        found_centre,
        n_valleys,
        reference,
        reference_centre,
        nominal_radius,
        out,
        centre_out,
    )
    return _settle_touching(h0, out)


@_table_step
def _place_wheel(
    u, tilt, yaw, taping_half_distance, nominal_radius, wheel, rail, Y, Z, vertical_gap, lead
):
    """The yawed wheel's envelope, tilted, with its taping point at (u, 0): each sample's
    position (``Y``, ``Z``), vertical gap to the rail and contact lead; returns the rigid
    contact height h0 (the height that closes the lowest vertical gap, over the samples)."""
    wheel_y, wheel_z, wheel_normal_y, wheel_normal_z, _ = wheel
    rail_y, rail_z = rail[0], rail[1]
    c = np.cos(tilt)
    s = np.sin(tilt)
    lowest = np.inf
    for j in range(wheel_y.size):
        y_env, z_env, lead[j] = yawed_envelope(
            wheel_y,
            wheel_z,
            wheel_normal_y,
            wheel_normal_z,
            yaw,
            taping_half_distance,
            nominal_radius,
            j,
        )
        Y[j] = u + c * y_env - s * z_env
        Z[j] = s * y_env + c * z_env
        vertical_gap[j] = Z[j] - _rail_height(rail_y, rail_z, Y[j])
        if vertical_gap[j] < lowest:
            lowest = vertical_gap[j]
    return -lowest


@_table_step
def _normal_gaps(tilt, h0, Y, Z, vertical_gap, wheel, rail, distance, rail_index, rail_t):
    """Signed normal distance to the rail of each candidate wheel point at h0 (``distance``,
    inf where it is no candidate) and the rail point it projects onto (segment ``rail_index``
    at parameter ``rail_t``). The closest-point search is written out in the loop over the
    wheel samples: as a function of its own it made the table build 13 % slower."""
    wheel_normal_y, wheel_normal_z = wheel[2], wheel[3]
    rail_y, rail_z, rail_normal_y, rail_normal_z, _ = rail
    m = rail_y.size
    c = np.cos(tilt)
    s = np.sin(tilt)
    for j in range(Y.size):
        # steep wheel points (flanks, back) are candidates whatever their vertical gap
        steep = abs(c * wheel_normal_y[j] - s * wheel_normal_z[j]) > 0.3
        gap_here = vertical_gap[j] + h0
        if not (gap_here < CANDIDATE_GAP or steep):
            continue
        py = Y[j]
        pz = Z[j] + h0
        # the rail point right below is gap_here away, so the closest one is no farther
        # laterally than that (plus a sample): a narrow window for the tread, wide for flanks
        window = SEARCH_WINDOW
        if gap_here >= 0.0 and gap_here + 2e-4 < window:
            window = gap_here + 2e-4
        k0 = _lower_bound(rail_y, py - window)
        k1 = _lower_bound(rail_y, py + window)
        if k1 >= m:
            k1 = m - 1
        if k0 > k1:
            continue
        # closest rail sample: a coarse pass every COARSE samples, then the fine samples
        # around the coarse winner (the distance is unimodal on that scale)
        best = np.inf
        best_k = -1
        for k in range(k0, k1 + 1, COARSE):
            d2 = (py - rail_y[k]) ** 2 + (pz - rail_z[k]) ** 2
            if d2 < best:
                best = d2
                best_k = k
        f0 = max(k0, best_k - COARSE)
        f1 = min(k1, best_k + COARSE)
        for k in range(f0, f1 + 1):
            d2 = (py - rail_y[k]) ** 2 + (pz - rail_z[k]) ** 2
            if d2 < best:
                best = d2
                best_k = k
        if best_k < 0 or best > (2.0 * SEARCH_WINDOW) ** 2:
            continue
        # refine on the neighbouring segment that the point projects onto
        k = best_k
        t_best = 0.0
        k_seg = k
        for kk in (k - 1, k):
            if kk < 0 or kk + 1 >= m:
                continue
            sy = rail_y[kk + 1] - rail_y[kk]
            sz = rail_z[kk + 1] - rail_z[kk]
            ll = sy * sy + sz * sz
            if ll <= 0.0:
                continue
            t = ((py - rail_y[kk]) * sy + (pz - rail_z[kk]) * sz) / ll
            if 0.0 <= t <= 1.0:
                qy = rail_y[kk] + t * sy
                qz = rail_z[kk] + t * sz
                d2 = (py - qy) ** 2 + (pz - qz) ** 2
                if d2 <= best:
                    best = d2
                    k_seg = kk
                    t_best = t
        if t_best == 0.0:
            k_seg = k
        k_next = min(k_seg + 1, m - 1)
        ny = rail_normal_y[k_seg] + t_best * (rail_normal_y[k_next] - rail_normal_y[k_seg])
        nz = rail_normal_z[k_seg] + t_best * (rail_normal_z[k_next] - rail_normal_z[k_seg])
        norm = np.sqrt(ny * ny + nz * nz)
        qy = rail_y[k_seg] + t_best * (rail_y[k_next] - rail_y[k_seg])
        qz = rail_z[k_seg] + t_best * (rail_z[k_next] - rail_z[k_seg])
        distance[j] = ((py - qy) * ny + (pz - qz) * nz) / norm
        rail_index[j] = k_seg
        rail_t[j] = t_best


@_table_step
def _settle_touching(h0, out):
    """h0 with the touching candidate's clearance exactly zero, and ``out``'s clearances moved
    with it.

    The vertical gap that gave h0 was minimised over the samples only; the refined normal
    clearance of the touching candidate is a little off zero. The wheel moves along the
    vertical so that it is exactly zero, and every candidate's clearance by the same motion.
    """
    touching = 0
    for slot in range(1, N_SLOTS):
        if out[slot, Q_CLEARANCE] < out[touching, Q_CLEARANCE]:
            touching = slot
    cos_touching = np.cos(out[touching, Q_CONTACT_ANGLE])
    if cos_touching > 0.2 and abs(out[touching, Q_CLEARANCE]) < 1e-4:
        dh = -out[touching, Q_CLEARANCE] / cos_touching
        h0 += dh
        for slot in range(N_SLOTS):
            if out[slot, Q_CLEARANCE] < FAR_CLEARANCE:
                out[slot, Q_CLEARANCE] += dh * np.cos(out[slot, Q_CONTACT_ANGLE])
    return h0


@_table_step_nrt
def _gap_valleys(distance, valley_index, valley_rise, valley_share, valley_link, valley_region):
    """Separate valleys of the normal gap ``distance`` (inf: not a candidate) along the wheel.

    Fills ``valley_index`` (the sample at each valley's floor, increasing), ``valley_rise``
    (the climb of the gap from its floor to the ridge towards the nearest deeper valley, its
    parent; for the deepest valley the climb to the ridge of its most level child, inf if it
    has none; see MERGE_RIDGE), ``valley_share`` (the share of the interpenetration above that
    ridge it leaves to the other valley, see Q_RIDGE_SHARE), ``valley_link`` (1 where the rise
    is towards a parent) and ``valley_region`` (the gap up to which its region reaches for the
    slot matching: REGION_DEPTH above the floor, but not over its ridges) and returns their
    number: at most N_SLOTS.
    """
    floor = np.empty(MAX_VALLEYS, dtype=np.int64)
    depth = np.empty(MAX_VALLEYS)
    ridge = np.empty(MAX_VALLEYS)  # ridge[k]: the highest gap between valley k and k + 1
    count = _sampled_valleys(distance, floor, depth, ridge)
    count = _merge_shallow_valleys(floor, depth, ridge, count)
    rise_of = np.empty(MAX_VALLEYS)
    parent_of = np.empty(MAX_VALLEYS, dtype=np.int64)
    below_of = np.empty(MAX_VALLEYS)
    _valley_parents(depth, ridge, count, rise_of, parent_of, below_of)
    share_of = np.zeros(MAX_VALLEYS)
    link_of = np.zeros(MAX_VALLEYS, dtype=np.int64)  # 1: the rise is towards the parent
    _ridge_shares(parent_of, below_of, count, rise_of, share_of, link_of)
    region_of = np.empty(MAX_VALLEYS)
    for v in range(count):
        region_of[v] = depth[v] + REGION_DEPTH
        if v > 0:
            region_of[v] = min(region_of[v], ridge[v - 1])
        if v < count - 1:
            region_of[v] = min(region_of[v], ridge[v])
    count = _keep_strongest_valleys(floor, depth, rise_of, share_of, link_of, region_of, count)
    for v in range(count):
        valley_index[v] = floor[v]
        valley_rise[v] = rise_of[v]
        valley_share[v] = share_of[v]
        valley_link[v] = link_of[v]
        valley_region[v] = region_of[v]
    return count


@_table_step
def _sampled_valleys(distance, floor, depth, ridge):
    """The floors of the gap along the wheel samples (``floor``: sample, ``depth``: gap) and
    the highest gap between neighbouring floors (``ridge``, inf across a non-candidate);
    returns their number, at most MAX_VALLEYS."""
    n = distance.size
    count = 0
    highest = -np.inf  # highest gap since the last floor (inf across a non-candidate)
    for j in range(n):
        d = distance[j]
        if not np.isfinite(d):
            highest = np.inf
            continue
        highest = max(highest, d)
        left = distance[j - 1] if j > 0 else np.inf
        right = distance[j + 1] if j + 1 < n else np.inf
        # a floor: not above its left neighbour, below its right one (a flat floor of equal
        # samples counts once, at its last sample)
        if not (d <= left and d < right):
            continue
        if count == MAX_VALLEYS:
            # no room (a wavy measured profile): the last two become one, at the lower floor
            if depth[count - 1] <= d:
                continue
            if count > 1:
                ridge[count - 2] = max(ridge[count - 2], highest)
            count -= 1
        elif count > 0:
            ridge[count - 1] = highest
        floor[count] = j
        depth[count] = d
        count += 1
        highest = d
    return count


@_table_step
def _merge_shallow_valleys(floor, depth, ridge, count):
    """Merge each valley whose ridge to a neighbour rises less than MERGE_RIDGE above its floor
    into that neighbour (the lower pair first): it is part of the other's contact region at
    any working approach. Returns the number of valleys left."""
    while count > 1:
        lowest = np.inf
        k_low = -1
        for k in range(count - 1):
            rise = ridge[k] - max(depth[k], depth[k + 1])
            if rise < lowest:
                lowest = rise
                k_low = k
        if lowest >= MERGE_RIDGE:
            break
        drop = k_low if depth[k_low] > depth[k_low + 1] else k_low + 1
        # the ridge across the dropped valley is the higher of its two ridges
        if 0 < drop < count - 1:
            ridge[drop - 1] = max(ridge[drop - 1], ridge[drop])
        for k in range(drop, count - 1):
            floor[k] = floor[k + 1]
            depth[k] = depth[k + 1]
        for k in range(drop, count - 2):
            ridge[k] = ridge[k + 1]
        count -= 1
    return count


@_table_step
def _valley_parents(depth, ridge, count, rise_of, parent_of, below_of):
    """Rise (prominence): the climb from each floor to the ridge towards the nearest deeper
    valley on either side, the lower of the two (inf for the deepest): once the approach
    floods that ridge the two regions are one (merge tree of the interpenetration). That
    deeper valley is the parent (``parent_of``, -1 for none), ``below_of`` how much deeper it
    is."""
    for v in range(count):
        prominence = np.inf
        parent = -1
        climb = -np.inf
        for k in range(v - 1, -1, -1):
            climb = max(climb, ridge[k])
            if depth[k] <= depth[v]:
                prominence = climb - depth[v]
                parent = k
                break
        climb = -np.inf
        for k in range(v + 1, count):
            climb = max(climb, ridge[k - 1])
            if depth[k] <= depth[v]:
                if climb - depth[v] < prominence:
                    prominence = climb - depth[v]
                    parent = k
                break
        rise_of[v] = prominence
        parent_of[v] = parent
        below_of[v] = depth[v] - depth[parent] if parent >= 0 else np.inf


@_table_step
def _ridge_shares(parent_of, below_of, count, rise_of, share_of, link_of):
    """Share of the interpenetration above its ridge which a valley leaves to the other one.

    All of it for a valley well above its parent (the parent's floor carries the joined
    region), half of it for two floors level (so nothing jumps when their depths cross),
    smoothstep over LEVEL_BAND in between, and all of it again as the ridge sinks to the
    build-time merge (so the merge is continuous; the price: where two floors whose ridge
    rises less than 2 MERGE_RIDGE cross in depth, the shares jump); the parent-less (deepest)
    valley leaves its most level child the complement, over the same ridge (its ``rise_of``
    becomes that ridge's rise from its own floor), so the shares of a pair always add up to
    one: nothing counted twice, nothing lost. ``link_of``: 1 where the rise is towards the
    parent.
    """
    for v in range(count):
        if parent_of[v] >= 0:
            # a valley about to be merged (rise towards MERGE_RIDGE) leaves everything to its
            # parent, level or not, so that the merge is continuous (see _merge_weight)
            x = max(min(below_of[v] / LEVEL_BAND, 1.0), 1.0 - _merge_weight(rise_of[v]))
            share_of[v] = 0.5 * (1.0 + x * x * (3.0 - 2.0 * x))
            link_of[v] = 1
    for v in range(count):
        if parent_of[v] >= 0:
            continue
        child = -1
        for c in range(count):
            if parent_of[c] == v and (child < 0 or below_of[c] < below_of[child]):
                child = c
        if child >= 0:
            rise_of[v] = rise_of[child] + below_of[child]
            share_of[v] = 1.0 - share_of[child]


@_table_step
def _keep_strongest_valleys(floor, depth, rise_of, share_of, link_of, region_of, count):
    """At most N_SLOTS valleys: the ones that can carry least go, i.e. the smallest of the
    penetration their patch can reach (its rise, for a valley that leaves all above its
    ridge to its parent) and the approach left before they come within reach (a valley
    farther than LOOKUP_FAR_CLEARANCE from the rail carries nothing). Returns the number
    kept."""
    while count > N_SLOTS:
        worst = 0
        worst_score = np.inf
        for v in range(count):
            reach = rise_of[v] if share_of[v] >= 1.0 else np.inf
            score = min(reach, LOOKUP_FAR_CLEARANCE - depth[v])
            if score < worst_score:
                worst_score = score
                worst = v
        for k in range(worst, count - 1):
            floor[k] = floor[k + 1]
            depth[k] = depth[k + 1]
            rise_of[k] = rise_of[k + 1]
            share_of[k] = share_of[k + 1]
            link_of[k] = link_of[k + 1]
            region_of[k] = region_of[k + 1]
        count -= 1
    return count


@_table_step
def _merge_weight(rise):
    """0 for a sampled ridge rise at MERGE_RIDGE (where the build merges the valley into its
    parent), 1 from 2 MERGE_RIDGE on (smoothstep): how much of its own a valley keeps."""
    x = min(max((rise - MERGE_RIDGE) / MERGE_RIDGE, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


@_table_step
def _stored_rise(rise, refined_rise, towards_parent):
    """Q_RIDGE_RISE of a valley whose sampled rise is ``rise`` and whose rise above its refined
    (sub-sample) floor is ``refined_rise``: FAR_CLEARANCE for a valley alone (no ridge to
    flood). Towards the parent (``towards_parent``) the stored rise is weighted by
    ``_merge_weight``, so a valley about to be merged carries nothing."""
    if not np.isfinite(rise):
        return FAR_CLEARANCE
    if not towards_parent:
        return refined_rise
    return refined_rise * _merge_weight(rise)


@_table_step
def _region_centre(distance, j_floor, level, wheel_y):
    """Wheel y of the gap-weighted centre of the region of a floor: where the gap is below
    ``level`` (REGION_DEPTH above the floor, at most its ridges: see ``_gap_valleys``)."""
    n = distance.size
    total = 0.0
    moment = 0.0
    j = j_floor
    while j >= 0 and distance[j] < level:
        total += level - distance[j]
        moment += (level - distance[j]) * wheel_y[j]
        j -= 1
    j = j_floor + 1
    while j < n and distance[j] < level:
        total += level - distance[j]
        moment += (level - distance[j]) * wheel_y[j]
        j += 1
    if total <= 0.0:
        return wheel_y[j_floor]
    return moment / total


@_table_step
def _valley_quantities(
    j_min,
    rise,
    share,
    link,
    distance,
    rail_index,
    rail_t,
    nominal_radius,
    wheel,
    rail,
    lead,
    row,
):
    """The Q_* quantities of the valley whose floor is wheel sample ``j_min`` into ``row``
    (``rise``, ``share``, ``link``: its ridge rise from the samples, the share it leaves above
    that ridge, 1 if the ridge is towards its parent: see ``_gap_valleys``; ``lead``: each
    wheel sample's contact lead on the yawed wheel)."""
    wheel_y, wheel_z, _, wheel_normal_z, wheel_curvature = wheel
    rail_y, _, rail_normal_y, rail_normal_z, rail_curvature = rail
    n = distance.size
    m = rail_y.size
    best = distance[j_min]
    # parabolic refinement of the minimum between neighbouring samples
    offset = 0.0
    refined = best
    if 0 < j_min < n - 1:
        dm = distance[j_min - 1]
        dp = distance[j_min + 1]
        if np.isfinite(dm) and np.isfinite(dp):
            curv = dm - 2.0 * best + dp
            if curv > 0.0:
                offset = 0.5 * (dm - dp) / curv
                offset = min(0.5, max(-0.5, offset))
                refined = best - 0.25 * (dm - dp) * offset
    j_other = j_min + 1 if offset >= 0.0 else j_min - 1
    w = abs(offset)
    if j_other < 0 or j_other >= n or not np.isfinite(distance[j_other]):
        j_other = j_min
        w = 0.0
    # interpolated wheel-side quantities
    wy = (1 - w) * wheel_y[j_min] + w * wheel_y[j_other]
    wz = (1 - w) * wheel_z[j_min] + w * wheel_z[j_other]
    wnz = (1 - w) * wheel_normal_z[j_min] + w * wheel_normal_z[j_other]
    wk = (1 - w) * wheel_curvature[j_min] + w * wheel_curvature[j_other]
    # rail side at the projection of each of the two samples
    ry = 0.0
    rk = 0.0
    rny = 0.0
    rnz = 0.0
    for jj, weight in ((j_min, 1.0 - w), (j_other, w)):
        k = rail_index[jj]
        kn = min(k + 1, m - 1)
        t = rail_t[jj]
        ry += weight * (rail_y[k] + t * (rail_y[kn] - rail_y[k]))
        rk += weight * (rail_curvature[k] + t * (rail_curvature[kn] - rail_curvature[k]))
        rny += weight * (rail_normal_y[k] + t * (rail_normal_y[kn] - rail_normal_y[k]))
        rnz += weight * (rail_normal_z[k] + t * (rail_normal_z[kn] - rail_normal_z[k]))
    radius = nominal_radius - wz
    row[Q_CLEARANCE] = refined
    # the ridge stands that much higher above the refined floor than above the sampled one
    row[Q_RIDGE_RISE] = _stored_rise(rise, rise + (best - refined), link == 1)
    row[Q_RIDGE_SHARE] = share
    # rail normal n = (-sin(gamma), cos(gamma))
    row[Q_CONTACT_ANGLE] = np.arctan2(-rny, rnz)
    row[Q_ROLLING_RADIUS] = radius
    row[Q_WHEEL_Y] = wy
    row[Q_RAIL_Y] = ry
    # Meusnier: normal section along the rolling direction of a body of revolution
    row[Q_WHEEL_CURVATURE_X] = max(-wnz, 0.0) / radius
    row[Q_WHEEL_CURVATURE_Y] = wk
    row[Q_RAIL_CURVATURE_Y] = rk
    row[Q_LEAD] = (1 - w) * lead[j_min] + w * lead[j_other]


@_table_step
def _empty_slot(nominal_radius, row):
    """A slot with no patch: clearance FAR_CLEARANCE, neutral geometry."""
    row[Q_CLEARANCE] = FAR_CLEARANCE
    row[Q_CONTACT_ANGLE] = 0.0
    row[Q_ROLLING_RADIUS] = nominal_radius
    row[Q_WHEEL_Y] = 0.0
    row[Q_RAIL_Y] = 0.0
    row[Q_WHEEL_CURVATURE_X] = 1.0 / nominal_radius
    row[Q_WHEEL_CURVATURE_Y] = 0.0
    row[Q_RAIL_CURVATURE_Y] = 0.0
    row[Q_LEAD] = 0.0
    row[Q_RIDGE_RISE] = 0.0
    row[Q_RIDGE_SHARE] = 1.0


@_table_step
def _strength(row):
    """How much load a candidate's own patch can take, for the order of the slot matching: its
    ridge rise (the penetration it keeps) plus the share of the joined region above the ridge
    that it keeps, as FAR_CLEARANCE x (1 - share): the deepest valley first, a valley level
    with its neighbour before one that keeps only its peak, a valley that has just appeared
    (rise near zero, share 1) last; and at most the approach left before a valley comes
    within LOOKUP_FAR_CLEARANCE of the rail (a valley millimetres away, alone beyond a
    non-candidate stretch of the wheel, has no deeper neighbour but carries nothing)."""
    keeps = row[Q_RIDGE_RISE] + (1.0 - row[Q_RIDGE_SHARE]) * FAR_CLEARANCE
    return min(keeps, LOOKUP_FAR_CLEARANCE - row[Q_CLEARANCE])


@_table_step_nrt
def _assign_slots(
    found, found_centre, n_found, reference, reference_centre, nominal_radius, out, centre_out
):
    """Put the ``n_found`` valleys (rows of ``found``) into the slots of ``out``.

    Each valley takes the slot whose valley at the first ``reference`` node (all slots empty:
    no such node) had its region centre nearest on the wheel, within SLOT_MATCH, the valleys
    with the highest ridge rise first (the deepest valley first); the others likewise from the
    second reference node, then an empty slot, the field-most valley the lowest one. So a patch
    keeps its slot from node to node, and a slot that gains or loses its patch does so
    through the clearance growing to FAR_CLEARANCE between nodes. The rise decides the order
    because a valley that has just appeared (rise near zero, so it carries nothing) must not
    take the slot of the valley that carries the load: where the floor of a flat tread region
    jumps 16 mm between tilt nodes, the new valley can lie nearer to the reference's floor.
    """
    slot_of = np.empty(N_SLOTS, dtype=np.int64)
    taken = np.zeros(N_SLOTS, dtype=np.bool_)
    for v in range(N_SLOTS):
        slot_of[v] = -1
    # valleys by decreasing rise (stable: equal rises keep their order along the wheel)
    order = np.empty(N_SLOTS, dtype=np.int64)
    strength = np.empty(N_SLOTS)
    for v in range(n_found):
        order[v] = v
        strength[v] = _strength(found[v])
    for a in range(1, n_found):
        v = order[a]
        b = a
        while b > 0 and strength[order[b - 1]] < strength[v]:
            order[b] = order[b - 1]
            b -= 1
        order[b] = v
    for r in range(reference.shape[0]):
        for a in range(n_found):
            v = order[a]
            if slot_of[v] >= 0:
                continue
            best = SLOT_MATCH
            best_s = -1
            strong = strength[v] >= WEAK_RISE
            for s in range(N_SLOTS):
                if taken[s] or not reference[r, s, Q_CLEARANCE] < FAR_CLEARANCE:
                    continue
                if strong and _strength(reference[r, s]) < WEAK_RISE:
                    continue  # a valley that carries load does not take a weak one's slot
                gap = abs(found_centre[v] - reference_centre[r, s])
                if gap < best:
                    best = gap
                    best_s = s
            if best_s >= 0:
                slot_of[v] = best_s
                taken[best_s] = True
    for v in range(n_found - 1, -1, -1):
        if slot_of[v] >= 0:
            continue
        # a slot empty at both references, else one whose valley found no successor
        for s in range(N_SLOTS):
            if taken[s]:
                continue
            empty = True
            for r in range(reference.shape[0]):
                if reference[r, s, Q_CLEARANCE] < FAR_CLEARANCE:
                    empty = False
            if empty:
                slot_of[v] = s
                break
        if slot_of[v] < 0:
            for s in range(N_SLOTS):
                if not taken[s]:
                    slot_of[v] = s
                    break
        taken[slot_of[v]] = True
    for s in range(N_SLOTS):
        if not taken[s]:
            _empty_slot(nominal_radius, out[s])
            centre_out[s] = 0.0
    for v in range(n_found):
        for q in range(N_QUANTITIES):
            out[slot_of[v], q] = found[v, q]
        centre_out[slot_of[v]] = found_centre[v]


@kernel(entry=True, nrt=True)
def _build_table(
    u_grid,
    tilt_grid,
    yaw_grid,
    taping_half_distance,
    nominal_radius,
    wheel,
    rail,
):
    # Serial: with ``parallel=True`` and prange the build took 0.61 s instead of 0.58 s on this
    # 2-core machine and compiling it 6.5 s instead of 5.1 s; the tables are kept on disk anyway.
    # Serial also because each node takes its slots from neighbours already built: the node
    # at the yaw before, the column towards the middle tilt (built first), then the previous u
    # (see _assign_slots).
    nu = u_grid.size
    nt = tilt_grid.size
    ny = yaw_grid.size
    values = np.empty((N_SLOTS, N_QUANTITIES, nu, nt, ny))
    height = np.empty((nu, nt, ny))
    centres = np.zeros((N_SLOTS, nu, nt, ny))
    out = np.empty((N_SLOTS, N_QUANTITIES))
    reference = np.empty((3, N_SLOTS, N_QUANTITIES))
    reference_centre = np.zeros((3, N_SLOTS))
    refs = np.empty((3, 3), dtype=np.int64)  # (u, tilt, yaw) index of each reference node
    # the node's patch centres, contiguous: passing the strided centres[:, i, k, m] compiled
    # wheel_on_rail and _assign_slots a second time (for that layout) besides the contiguous
    # one of ContactGeometry.exact
    centre_out = np.empty(N_SLOTS)
    middle = nt // 2
    for m in range(ny):
        for column in range(nt):
            # middle, middle + 1, ..., nt - 1, middle - 1, ..., 0
            k = middle + column if middle + column < nt else nt - 1 - column
            k_tilt = k - 1 if k > middle else k + 1  # the neighbouring tilt, towards the middle
            for i in range(nu):
                # references: first the same (u, tilt) node in the yaw plane before (the
                # envelope changes gaps by µm from one yaw node to the next, so the planes keep
                # one labelling: taking the plane's own neighbours first, the planes' labels
                # drift apart after the first merge that falls between other nodes, ~2800 slot
                # jumps along yaw), then in every plane the same neighbours as at yaw 0: the
                # neighbouring tilt column (towards the middle, built before), then the
                # previous u in this column (at the middle tilt only the previous u)
                if k == middle:
                    refs[1, 0], refs[1, 1], refs[1, 2] = i - 1, k, m
                    refs[2, 0], refs[2, 1], refs[2, 2] = -1, k, m
                else:
                    refs[1, 0], refs[1, 1], refs[1, 2] = i, k_tilt, m
                    refs[2, 0], refs[2, 1], refs[2, 2] = i - 1, k, m
                refs[0, 0], refs[0, 1], refs[0, 2] = (i if m > 0 else -1), k, m - 1
                _load_references(values, centres, refs, reference, reference_centre)
                for slot in range(N_SLOTS):
                    centre_out[slot] = centres[slot, i, k, m]
                height[i, k, m] = wheel_on_rail(
                    u_grid[i],
                    tilt_grid[k],
                    yaw_grid[m],
                    taping_half_distance,
                    nominal_radius,
                    wheel,
                    rail,
                    reference,
                    reference_centre,
                    out,
                    centre_out,
                )
                for slot in range(N_SLOTS):
                    for q in range(N_QUANTITIES):
                        values[slot, q, i, k, m] = out[slot, q]
                    centres[slot, i, k, m] = centre_out[slot]
    return values, height, centres


@_table_step
def _load_references(values, centres, refs, reference, reference_centre):
    """The candidates and region centres of the reference nodes ``refs`` (rows of (u, tilt,
    yaw) indices; u index -1: no such node, all slots empty) into ``reference`` and
    ``reference_centre`` (see :func:`wheel_on_rail`)."""
    for r in range(refs.shape[0]):
        i_ref, k_ref, m_ref = refs[r, 0], refs[r, 1], refs[r, 2]
        exists = i_ref >= 0
        for slot in range(N_SLOTS):
            for q in range(N_QUANTITIES):
                if exists:
                    reference[r, slot, q] = values[slot, q, i_ref, k_ref, m_ref]
                else:
                    reference[r, slot, q] = FAR_CLEARANCE if q == Q_CLEARANCE else 0.0
            reference_centre[r, slot] = centres[slot, i_ref, k_ref, m_ref] if exists else 0.0


@kernel(entry=True)
def lookup(u0, du, tilt0, dtilt, dyaw, values, height, u, tilt, yaw, out):
    """Trilinear interpolation of one wheel's table at (u, tilt, yaw); returns h0.

    ``values`` (nu, ntilt, nyaw, N_SLOTS, N_QUANTITIES) and ``height`` (nu, ntilt, nyaw) as
    :meth:`WheelTable.arrays` gives them; the yaw nodes are 0, dyaw, 2 dyaw, ... (canonical
    yaw relative to the rail): the yawed envelope is even in the yaw and the lead odd (see
    ``yawed_envelope``), so |yaw| is looked up and the lead takes the yaw's sign. ``out``
    (N_SLOTS x N_QUANTITIES) receives the interpolated candidates. Outside the grid the nearest
    edge is used (callers check the lateral range: see ``WheelTable.u_range``; beyond the yaw
    range the geometry of the largest tabulated yaw is used). A candidate whose clearance is
    above ``LOOKUP_FAR_CLEARANCE`` gets its other quantities from one node.
    """
    nu = height.shape[0]
    nt = height.shape[1]
    ny = height.shape[2]
    x = (u - u0) / du
    i = int(np.floor(x))
    if i < 0:
        i = 0
    elif i > nu - 2:
        i = nu - 2
    fx = min(max(x - i, 0.0), 1.0)
    if nt > 1:
        yk = (tilt - tilt0) / dtilt
        k = int(np.floor(yk))
        if k < 0:
            k = 0
        elif k > nt - 2:
            k = nt - 2
        fy = min(max(yk - k, 0.0), 1.0)
        k1 = k + 1
    else:
        k = 0
        k1 = 0
        fy = 0.0
    if ny > 1:
        ym = abs(yaw) / dyaw
        m = int(np.floor(ym))
        if m > ny - 2:
            m = ny - 2
        f_yaw = min(ym - m, 1.0)
        m1 = m + 1
    else:
        m = 0
        m1 = 0
        f_yaw = 0.0
    lead_sign = -1.0 if yaw < 0.0 else 1.0
    w00 = (1 - fx) * (1 - fy)
    w10 = fx * (1 - fy)
    w01 = (1 - fx) * fy
    w11 = fx * fy
    g0 = 1.0 - f_yaw
    # The trilinear sum is written out three times (the clearance first, then every quantity,
    # the height) rather than called: this runs for every wheel at every right-hand side, where
    # a call per quantity would cost (the closest-point search, called per wheel sample from
    # its own function, made the table build 13 % slower).
    for slot in range(values.shape[3]):
        clearance = g0 * (
            w00 * values[i, k, m, slot, Q_CLEARANCE]
            + w10 * values[i + 1, k, m, slot, Q_CLEARANCE]
            + w01 * values[i, k1, m, slot, Q_CLEARANCE]
            + w11 * values[i + 1, k1, m, slot, Q_CLEARANCE]
        ) + f_yaw * (
            w00 * values[i, k, m1, slot, Q_CLEARANCE]
            + w10 * values[i + 1, k, m1, slot, Q_CLEARANCE]
            + w01 * values[i, k1, m1, slot, Q_CLEARANCE]
            + w11 * values[i + 1, k1, m1, slot, Q_CLEARANCE]
        )
        if clearance > LOOKUP_FAR_CLEARANCE:
            # far from the rail: no load whatever the other quantities, so they are read from
            # one node (a third of the trilinear lookup's cost when one patch of three is near)
            for q in range(values.shape[4]):
                out[slot, q] = values[i, k, m, slot, q]
            out[slot, Q_CLEARANCE] = clearance
            out[slot, Q_LEAD] *= lead_sign
            continue
        for q in range(values.shape[4]):
            out[slot, q] = g0 * (
                w00 * values[i, k, m, slot, q]
                + w10 * values[i + 1, k, m, slot, q]
                + w01 * values[i, k1, m, slot, q]
                + w11 * values[i + 1, k1, m, slot, q]
            ) + f_yaw * (
                w00 * values[i, k, m1, slot, q]
                + w10 * values[i + 1, k, m1, slot, q]
                + w01 * values[i, k1, m1, slot, q]
                + w11 * values[i + 1, k1, m1, slot, q]
            )
        out[slot, Q_LEAD] *= lead_sign
    return g0 * (
        w00 * height[i, k, m]
        + w10 * height[i + 1, k, m]
        + w01 * height[i, k1, m]
        + w11 * height[i + 1, k1, m]
    ) + f_yaw * (
        w00 * height[i, k, m1]
        + w10 * height[i + 1, k, m1]
        + w01 * height[i, k1, m1]
        + w11 * height[i + 1, k1, m1]
    )


# ----------------------------------------------------------------------------------------------
# Python layer
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackSetup:
    """Rails on the track: profile, gauge and where it is measured, inclination."""

    rail: Profile
    gauge: float = 1.435  #: [m] distance between the gauge points
    gauge_height: float = 0.014  #: [m] below the top of the rail where the gauge is measured
    inclination: float = 0.025  #: tangent of the rail inclination (1:40 -> 0.025)
    rail_right: Profile | None = None  #: right rail if different (canonical coordinates)


@dataclass(frozen=True)
class WheelsetSetup:
    """Wheels on their axle: profiles, flange-back distance, nominal rolling radius."""

    wheel: Profile
    flange_back: float = 1.360  #: [m] distance between the flange backs (back-to-back)
    nominal_radius: float = 0.46  #: [m] radius at the taping line
    wheel_right: Profile | None = None  #: right wheel if different (canonical coordinates)


@dataclass(frozen=True)
class GridSetup:
    """The (u, tilt, yaw) grid of the tables."""

    lateral_range: float = 0.012  #: [m] wheelset lateral displacement covered, each way
    lateral_step: float = 0.0001  #: [m]
    roll_range: float = 0.012  #: [rad] relative roll covered, each way
    roll_steps: int = 7  #: number of roll nodes (odd, so that roll 0 is a node)
    #: [rad] |yaw| of the axle relative to the rail covered (the angle of attack: of order
    #: 20-40 mrad for a tram bogie on R 25 m; Manchester A-2.2 goes to 24 mrad); beyond it
    #: the geometry of this yaw is used and the lead no longer grows
    yaw_range: float = 0.03
    #: number of |yaw| nodes from 0 to yaw_range (the table is even in the yaw, see ``lookup``):
    #: 7 nodes (5 mrad) keep the interpolation error of the flange's envelope, quadratic in the
    #: yaw, below about 5 µm of clearance (docs/model.md, "Contact")
    yaw_steps: int = 7
    wheel_sample_step: float = 0.0002  #: [m] arc-length step of the wheel samples
    rail_sample_step: float = 0.0001  #: [m] arc-length step of the rail samples


def _side_rail(rail: Profile, track: TrackSetup) -> tuple[Profile, float, float]:
    """Inclined rail with z = 0 at its top and the gauge point at y = 0; and the offsets.

    Returns the placed profile, the lateral offset of the gauge point in the inclined rail's
    own coordinates (to report contact positions in the profile's coordinates) and the gauge
    point height.
    """
    if not -0.1 <= track.inclination <= 0.1:
        raise InputError("inclination", track.inclination, "a tangent between -0.1 and 0.1")
    if track.gauge_height < 0 or track.gauge_height > 0.03:
        raise InputError("gauge height", track.gauge_height, "between 0 and 0.03 m")
    inclined = rail.rotated(float(np.arctan(track.inclination)))
    top = float(inclined.z.max())
    inclined = inclined.shifted(dz=-top)
    # gauge point: going from the head top towards the gauge side, first crossing of -h
    i_top = int(np.argmax(inclined.z))
    target = -track.gauge_height
    y_gauge = None
    for i in range(i_top, 0, -1):
        z1, z0 = inclined.z[i], inclined.z[i - 1]
        if z1 >= target >= z0 and z1 != z0:
            t = (z1 - target) / (z1 - z0)
            y_gauge = float(inclined.y[i] + t * (inclined.y[i - 1] - inclined.y[i]))
            break
    if y_gauge is None:
        raise InputError(
            "gauge height",
            track.gauge_height,
            f"within the gauge face of rail profile {rail.name!r} (no point that low)",
        )
    return inclined.shifted(dy=-y_gauge), y_gauge, target


def _wheel_parts(wheel: Profile, samples: ProfileSamples) -> tuple[float, float]:
    """(tread start, flange tip) lateral positions [m] that name the parts of the wheel.

    Tread: wheel y >= tread start (``Profile.tread_start_y`` or the default rule); flange
    (root, flank, tip): between it and the flange tip (the lowest point on the flange side);
    back: beyond the tip. A wheel with no flange is all tread. Names only: the contact search
    does not use them (patches are the valleys of the gap wherever they lie).
    """
    tread_start = wheel.tread_start_y
    if tread_start is None:
        tread_start = default_tread_start_y(wheel.y, wheel.z)
    if tread_start is None:  # a bare tread
        return float(samples.y[0]) - 1.0, float(samples.y[0]) - 1.0
    flange_side = samples.y < tread_start
    if not np.any(flange_side):
        return float(tread_start), float(tread_start)
    tip_y = float(samples.y[flange_side][int(np.argmin(samples.z[flange_side]))])
    return float(tread_start), tip_y


@dataclass
class WheelTable:
    """Contact-geometry table of one wheel over its rail, on an even (u, tilt, |yaw|) grid."""

    side: str  #: "left" or "right"
    u_grid: np.ndarray  #: [m] taping-point lateral position relative to the gauge point
    tilt_grid: np.ndarray  #: [rad] wheel tilt relative to the rail (canonical sense)
    yaw_grid: np.ndarray  #: [rad] |yaw| relative to the rail, from 0 (canonical sense)
    values: np.ndarray  #: (N_SLOTS, N_QUANTITIES, nu, ntilt, nyaw)
    height: np.ndarray  #: (nu, ntilt, nyaw) rigid contact height h0 of the taping point [m]
    rail_y_offset: float  #: add to Q_RAIL_Y to get the rail profile's own coordinate [m]
    #: (N_SLOTS, nu, ntilt, nyaw) wheel y of each patch's region centre (slot matching, see
    #: wheel_on_rail); not interpolated at run time [m]
    patch_centre: np.ndarray | None = None

    @property
    def u_range(self) -> tuple[float, float]:
        return float(self.u_grid[0]), float(self.u_grid[-1])

    @property
    def u_step(self) -> float:
        return float(self.u_grid[1] - self.u_grid[0])

    def arrays(self) -> tuple[float, float, float, float, float, np.ndarray, np.ndarray]:
        """Plain arguments of :func:`lookup` (u0, du, tilt0, dtilt, dyaw, node values, height).

        The node values are ``values`` reordered to (nu, ntilt, nyaw, N_SLOTS, N_QUANTITIES):
        the numbers of one grid node are then contiguous, so a lookup reads 8 short runs of
        memory instead of scattered ones (the tables of a wheelset are larger than a core's L2
        cache; the bilinear lookup's share of the right-hand side fell from 12 % this way).
        """
        du = float(self.u_grid[1] - self.u_grid[0])
        dtilt = float(self.tilt_grid[1] - self.tilt_grid[0]) if self.tilt_grid.size > 1 else 1.0
        dyaw = float(self.yaw_grid[1] - self.yaw_grid[0]) if self.yaw_grid.size > 1 else 1.0
        node_values = self.__dict__.get("_node_values")
        if node_values is None:
            node_values = np.ascontiguousarray(self.values.transpose(2, 3, 4, 0, 1))
            object.__setattr__(self, "_node_values", node_values)
        return (
            float(self.u_grid[0]),
            du,
            float(self.tilt_grid[0]),
            dtilt,
            dyaw,
            node_values,
            self.height,
        )

    def at(self, u: float, tilt: float = 0.0, yaw: float = 0.0) -> tuple[float, np.ndarray]:
        """(h0, candidates) by trilinear interpolation (see :func:`lookup`)."""
        out = np.empty((N_SLOTS, N_QUANTITIES))
        h0 = lookup(*self.arrays(), float(u), float(tilt), float(yaw), out)
        return h0, out


@dataclass
class _SideModel:
    """Samples of one side's wheel and placed rail, ready for the kernels."""

    side: str
    wheel_samples: ProfileSamples
    tread_start_y: float  #: wheel y where the tread begins (names the parts, see _wheel_parts)
    flange_tip_y: float  #: wheel y of the flange tip
    rail_samples: ProfileSamples
    rail_y_offset: float

    def part(self, wheel_y: float) -> int:
        """PART_TREAD, PART_FLANGE or PART_BACK: where on the wheel ``wheel_y`` lies."""
        if wheel_y >= self.tread_start_y:
            return PART_TREAD
        return PART_FLANGE if wheel_y >= self.flange_tip_y else PART_BACK

    def kernel_args(self) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
        """(wheel, rail): each the samples' (y, z, normal_y, normal_z, convex_curvature)."""
        return _kernel_samples(self.wheel_samples), _kernel_samples(self.rail_samples)


def _kernel_samples(samples: ProfileSamples) -> tuple[np.ndarray, ...]:
    return (
        samples.y, samples.z, samples.normal_y, samples.normal_z, samples.convex_curvature
    )


def _same_arrays(a, b) -> bool:
    """Whether two (nested tuples of) arrays hold the same numbers, dtypes and shapes."""
    if isinstance(a, tuple) or isinstance(b, tuple):
        return (isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b)
                and all(_same_arrays(x, y) for x, y in zip(a, b, strict=True)))
    return a.dtype == b.dtype and np.array_equal(a, b)


@dataclass
class ContactGeometry:
    """A wheelset on a track: placement of both wheels and their contact-geometry tables.

    Build it with :meth:`build`; then :meth:`rigid` gives the rigid single-point solution,
    ``left`` / ``right`` the per-wheel tables for the simulation kernels.
    """

    wheelset: WheelsetSetup
    track: TrackSetup
    grid: GridSetup
    #: lateral distance from the axle centre to each taping line [m]
    taping_half_distance: float
    left: WheelTable
    right: WheelTable
    build_time_s: float = 0.0
    _sides: dict[str, _SideModel] = field(default_factory=dict, repr=False)

    @classmethod
    def build(
        cls,
        wheelset: WheelsetSetup,
        track: TrackSetup,
        grid: GridSetup | None = None,
    ) -> ContactGeometry:
        import time

        grid = grid or GridSetup()
        _check_setup(wheelset, track, grid)
        start = time.perf_counter()
        fb_y = wheelset.wheel.flange_back_y
        assert fb_y is not None
        d = 0.5 * wheelset.flange_back - fb_y
        sides: dict[str, _SideModel] = {}
        for side in ("left", "right"):
            wheel = wheelset.wheel
            rail = track.rail
            if side == "right":
                wheel = wheelset.wheel_right or wheel
                rail = track.rail_right or rail
            placed, y_offset, _ = _side_rail(rail, track)
            ws = wheel.sample(grid.wheel_sample_step)
            rs = placed.sample(grid.rail_sample_step)
            tread_start, tip = _wheel_parts(wheel, ws)
            sides[side] = _SideModel(side, ws, tread_start, tip, rs, y_offset)
        # u of each wheel for the wheelset at lateral y and roll phi (see _wheel_pose)
        u_centre = d - 0.5 * track.gauge
        roll_margin = wheelset.nominal_radius * np.sin(grid.roll_range) + d * (
            1 - np.cos(grid.roll_range)
        )
        half = grid.lateral_range + roll_margin + 2 * grid.lateral_step
        n_u = int(np.ceil(2 * half / grid.lateral_step)) + 1
        u_grid = u_centre - half + grid.lateral_step * np.arange(n_u)
        tilt_grid = np.linspace(-grid.roll_range, grid.roll_range, grid.roll_steps)
        yaw_grid = np.linspace(0.0, grid.yaw_range, grid.yaw_steps)
        tables = {}
        built: list[tuple[tuple, tuple]] = []  # (kernel arguments, table arrays) per build
        for side, model in sides.items():
            arguments = model.kernel_args()
            for done, arrays in built:
                # the same numbers in (a symmetric wheelset on symmetric rails: each side in
                # its canonical sense): the same table out, without building it again (1.7 s)
                if _same_arrays(done, arguments):
                    values, height, centres = (array.copy() for array in arrays)
                    break
            else:
                values, height, centres = _build_table(
                    u_grid, tilt_grid, yaw_grid, d, wheelset.nominal_radius, *arguments
                )
                built.append((arguments, (values, height, centres)))
            if not np.all(np.isfinite(height)):
                raise ComputationError(
                    f"contact geometry: the {side} wheel finds no rail below it over part of "
                    "the lateral range; reduce --ymax or check the profiles and gauge"
                )
            tables[side] = WheelTable(
                side, u_grid, tilt_grid, yaw_grid, values, height, model.rail_y_offset, centres
            )
        geometry = cls(
            wheelset,
            track,
            grid,
            d,
            tables["left"],
            tables["right"],
            time.perf_counter() - start,
            sides,
        )
        geometry._check_nominal_position()
        return geometry

    # -- wheelset kinematics -----------------------------------------------------------------
    def wheel_pose(self, y: float, z: float, roll: float, side: str) -> tuple[float, float, float]:
        """(u, tilt, h) of a wheel for the axle at lateral y, height z (of the axle centre
        relative to the nominal radius above the rail top) and roll (about +x, left side up).
        """
        d = self.taping_half_distance
        r0 = self.wheelset.nominal_radius
        c, s = np.cos(roll), np.sin(roll)
        half_gauge = 0.5 * self.track.gauge
        if side == "left":
            y_taping = y + d * c + r0 * s
            z_taping = z + r0 + d * s - r0 * c
            return y_taping - half_gauge, roll, z_taping
        y_taping = y - d * c + r0 * s
        z_taping = z + r0 - d * s - r0 * c
        return -y_taping - half_gauge, -roll, z_taping

    def exact(self, side: str, u: float, tilt: float, yaw: float = 0.0) -> tuple[float, np.ndarray]:
        """(h0, candidates) computed directly (not interpolated) for one wheel; ``yaw`` relative
        to the rail in the wheel's canonical sense (:meth:`contact_yaw`).

        The patches take the slots of the table's nearest node, as the lookup would give them.
        """
        table = self.table(side)
        i = int(np.clip(np.rint((u - table.u_grid[0]) / table.u_step), 0, table.u_grid.size - 1))
        k = 0
        if table.tilt_grid.size > 1:
            dtilt = table.tilt_grid[1] - table.tilt_grid[0]
            k = int(
                np.clip(np.rint((tilt - table.tilt_grid[0]) / dtilt), 0, table.tilt_grid.size - 1)
            )
        m = 0  # the tables hold |yaw| (the envelope is even in the yaw)
        if table.yaw_grid.size > 1:
            dyaw = table.yaw_grid[1] - table.yaw_grid[0]
            m = int(np.clip(np.rint(abs(yaw) / dyaw), 0, table.yaw_grid.size - 1))
        out = np.empty((N_SLOTS, N_QUANTITIES))
        h0 = wheel_on_rail(
            float(u),
            float(tilt),
            float(yaw),
            self.taping_half_distance,
            self.wheelset.nominal_radius,
            *self._sides[side].kernel_args(),
            np.ascontiguousarray(table.values[None, :, :, i, k, m]),
            np.ascontiguousarray(table.patch_centre[None, :, i, k, m]),
            out,
            np.empty(N_SLOTS),
        )
        return float(h0), out

    def wheel_part(self, side: str, wheel_y: float) -> int:
        """Which part of the ``side`` wheel (PART_*) the wheel position ``wheel_y`` is on."""
        return self._sides[side].part(wheel_y)

    @staticmethod
    def contact_yaw(yaw: float, side: str) -> float:
        """Canonical yaw of a wheel's table lookup for the axle's yaw relative to the rail
        (+ nose to the left): the right wheel's canonical frame is the mirror image."""
        return yaw if side == "left" else -yaw

    def rigid(
        self, y: float, *, include_roll: bool = True, exact: bool = True, yaw: float = 0.0
    ) -> RigidContact:
        """Rigid single-point contact of the wheelset at lateral displacement y (+ left) and
        yaw relative to the rails (+ nose to the left).

        Solves roll and vertical position so that both wheels just touch their rails.
        ``include_roll=False`` keeps the axle level (a check: a cone then gives Δr = 2λy).
        """
        source = self.exact if exact else (lambda side, u, t, w: self.table(side).at(u, t, w))

        def evaluate(side: str, u: float, tilt: float) -> tuple[float, np.ndarray]:
            return source(side, u, tilt, self.contact_yaw(yaw, side))

        d = self.taping_half_distance
        r0 = self.wheelset.nominal_radius

        def roll_residual(roll: float) -> float:
            # roll implied by the two contact heights, minus the roll assumed for them
            u_l, t_l, _ = self.wheel_pose(y, 0.0, roll, "left")
            u_r, t_r, _ = self.wheel_pose(y, 0.0, roll, "right")
            h_l, _ = evaluate("left", u_l, t_l)
            h_r, _ = evaluate("right", u_r, t_r)
            return float(np.arcsin(np.clip((h_l - h_r) / (2 * d), -0.5, 0.5))) - roll

        roll = 0.0
        if include_roll:
            # Brent on a bracket: the fixed-point iteration contracts too slowly (or not at all)
            # in flange contact, where the contact height grows with tan(contact angle).
            bound = 0.1
            lo, hi = -bound, bound
            f_lo, f_hi = roll_residual(lo), roll_residual(hi)
            if f_lo * f_hi > 0:
                raise ComputationError(
                    f"rigid contact: no roll within ±{bound} rad balances the wheels at y = {y} m"
                )
            from scipy.optimize import brentq  # here: 0.6 s of import a warm run does not need

            roll = float(brentq(roll_residual, lo, hi, xtol=1e-13, rtol=1e-12))
        u_l, t_l, _ = self.wheel_pose(y, 0.0, roll, "left")
        u_r, t_r, _ = self.wheel_pose(y, 0.0, roll, "right")
        h_l, cand_l = evaluate("left", u_l, t_l)
        h_r, cand_r = evaluate("right", u_r, t_r)
        c, s = np.cos(roll), np.sin(roll)
        # axle-centre height from each side: z_taping = z + r0 ± d s - r0 c
        z_l = h_l - r0 - d * s + r0 * c
        z_r = h_r - r0 + d * s + r0 * c
        z = 0.5 * (z_l + z_r) if include_roll else max(z_l, z_r)
        return RigidContact(
            y=y,
            roll=roll,
            z=z,
            left=_single_point(cand_l, self.left.rail_y_offset, self._sides["left"]),
            right=_single_point(cand_r, self.right.rail_y_offset, self._sides["right"]),
        )

    def table(self, side: str) -> WheelTable:
        """The table of the "left" or "right" wheel."""
        return self.left if side == "left" else self.right

    def sweep(self, y_values: np.ndarray, **kwargs: bool) -> RigidSweep:
        """Rigid solution over lateral displacements; z relative to its value at y = 0."""
        results = [self.rigid(float(y), **kwargs) for y in y_values]
        centre = self.rigid(0.0, **kwargs).z
        return RigidSweep.from_results(np.asarray(y_values, dtype=float), results, centre)

    def _check_nominal_position(self) -> None:
        centred = self.rigid(0.0)
        for side, point in (("left", centred.left), ("right", centred.right)):
            if point.part != PART_TREAD:
                raise InputError(
                    "gauge",
                    self.track.gauge,
                    f"large enough for the flanges: with the wheelset centred the {side} wheel "
                    f"touches its rail with the {PART_NAMES[point.part]}, not the tread "
                    f"(flange-back distance {self.wheelset.flange_back} m)",
                )


@dataclass(frozen=True)
class SinglePoint:
    """The rigid contact of one wheel (the candidate with zero clearance)."""

    slot: int
    part: int  #: PART_TREAD, PART_FLANGE or PART_BACK: where on the wheel it touches
    rolling_radius: float
    contact_angle: float
    wheel_contact_y: float  #: on the wheel profile, from the taping line [m]
    rail_contact_y: float  #: on the rail profile, in its own (inclined) coordinates [m]
    n_patches: int  #: separate valleys of the gap (patches) within PATCH_GAP
    candidates: np.ndarray  #: all candidates (N_SLOTS x N_QUANTITIES)


#: clearance below which a second patch counts as touching in the rigid solution [m]
PATCH_GAP = 1e-4


def _single_point(candidates: np.ndarray, rail_y_offset: float, side: _SideModel) -> SinglePoint:
    slot = int(np.argmin(candidates[:, Q_CLEARANCE]))
    # every slot is a separate valley of the gap: count those nearly touching
    separate = candidates[:, Q_CLEARANCE] < PATCH_GAP
    separate[slot] = True
    row = candidates[slot]
    return SinglePoint(
        slot=slot,
        part=side.part(float(row[Q_WHEEL_Y])),
        rolling_radius=float(row[Q_ROLLING_RADIUS]),
        contact_angle=float(row[Q_CONTACT_ANGLE]),
        wheel_contact_y=float(row[Q_WHEEL_Y]),
        rail_contact_y=float(row[Q_RAIL_Y] + rail_y_offset),
        n_patches=int(separate.sum()),
        candidates=candidates.copy(),
    )


@dataclass(frozen=True)
class RigidContact:
    """Rigid single-point solution of the wheelset at one lateral displacement."""

    y: float
    roll: float
    z: float
    left: SinglePoint
    right: SinglePoint

    @property
    def delta_r(self) -> float:
        return self.left.rolling_radius - self.right.rolling_radius


@dataclass(frozen=True)
class RigidSweep:
    """Rigid solution over a range of lateral displacements (arrays of equal length)."""

    y: np.ndarray
    roll: np.ndarray
    z: np.ndarray
    delta_r: np.ndarray
    left: dict[str, np.ndarray]
    right: dict[str, np.ndarray]

    KEYS = ("rolling_radius", "contact_angle", "rail_contact_y", "wheel_contact_y", "n_patches")

    @classmethod
    def from_results(
        cls, y: np.ndarray, results: list[RigidContact], z_centre: float
    ) -> RigidSweep:
        def side(name: str) -> dict[str, np.ndarray]:
            points = [getattr(r, name) for r in results]
            return {key: np.array([getattr(p, key) for p in points]) for key in cls.KEYS} | {
                "slot": np.array([p.slot for p in points]),
                "part": np.array([p.part for p in points]),
            }

        return cls(
            y=y,
            roll=np.array([r.roll for r in results]),
            z=np.array([r.z for r in results]) - z_centre,
            delta_r=np.array([r.delta_r for r in results]),
            left=side("left"),
            right=side("right"),
        )

    def flange_contact_onset(
        self, min_contact_angle: float = np.radians(45.0)
    ) -> tuple[float | None, float | None]:
        """Smallest |y| at which the left (y > 0) and the right (y < 0) wheel touch on the
        flange flank (contact angle above ``min_contact_angle``), None where it does not happen
        within the sweep."""
        return self._onset(lambda side: self.__dict__[side]["contact_angle"] > min_contact_angle)

    def flange_zone_onset(self) -> tuple[float | None, float | None]:
        """Smallest |y| at which the rigid contact leaves the tread for the flange (the jump to
        the flange root / gauge corner), left and right wheel."""
        return self._onset(lambda side: self.__dict__[side]["part"] == PART_FLANGE)

    def _onset(self, condition) -> tuple[float | None, float | None]:
        onset: list[float | None] = []
        for side, sign in (("left", 1.0), ("right", -1.0)):
            # the left wheel's flange meets the left rail when the wheelset moves left (y > 0)
            hits = np.where(condition(side) & (sign * self.y > 0))[0]
            onset.append(float(np.min(np.abs(self.y[hits]))) if hits.size else None)
        return onset[0], onset[1]


def equivalent_conicity(y: np.ndarray, delta_r: np.ndarray, amplitude: float) -> float:
    """Equivalent conicity at a lateral amplitude [m] from the Δr(y) function.

    Linear regression of Δr over the lateral positions of a sinusoidal motion of that amplitude
    (weighted by the time spent at each position), i.e. the first-harmonic (describing-function)
    linearisation Δr ≈ 2 λ_e y — the EN 15302 regression idea. Δr(y) is interpolated
    linearly; the amplitude must be inside the tabulated range.
    """
    if not amplitude > 0:
        raise InputError("conicity amplitude", amplitude, "a positive lateral amplitude in m")
    if amplitude > min(-y[0], y[-1]) + 1e-12:
        raise InputError(
            "conicity amplitude",
            amplitude,
            f"within the lateral range of the table (±{min(-y[0], y[-1]):.4g} m)",
        )
    theta = np.linspace(0.0, 2 * np.pi, 2001)[:-1]
    lateral = amplitude * np.sin(theta)
    dr = np.interp(lateral, y, delta_r)
    # slope of the regression through the origin with sinusoidal weighting = <Δr·y>/<y²>
    slope = np.mean(dr * lateral) / np.mean(lateral * lateral)
    return float(0.5 * slope)


def _check_setup(wheelset: WheelsetSetup, track: TrackSetup, grid: GridSetup) -> None:
    for profile, what in ((wheelset.wheel, "wheel"), (track.rail, "rail")):
        if profile.kind != what:
            raise InputError(f"{what} profile", profile.name, f"a {what} profile")
    if not 0.5 < track.gauge < 2.0:
        raise InputError("gauge", track.gauge, "between 0.5 and 2.0 m")
    if not 0.5 < wheelset.flange_back < track.gauge:
        raise InputError(
            "flange back", wheelset.flange_back, f"between 0.5 m and the gauge ({track.gauge} m)"
        )
    if not 0.1 < wheelset.nominal_radius < 1.0:
        raise InputError("radius", wheelset.nominal_radius, "a rolling radius between 0.1 and 1 m")
    if not 0 < grid.lateral_range <= 0.05:
        raise InputError("ymax", grid.lateral_range, "between 0 and 0.05 m")
    if not 0 < grid.lateral_step <= grid.lateral_range:
        raise InputError(
            "dy", grid.lateral_step, f"positive and at most ymax ({grid.lateral_range})"
        )
    if grid.lateral_range / grid.lateral_step > 20000:
        raise InputError("dy", grid.lateral_step, "at least ymax / 20000")
    if not 0 <= grid.roll_range <= 0.1:
        raise InputError("roll range", grid.roll_range, "between 0 and 0.1 rad")
    if grid.roll_steps < 1 or (grid.roll_steps > 1 and grid.roll_range == 0):
        raise InputError("roll steps", grid.roll_steps, "at least 1 (1 when the roll range is 0)")
    if not 0 <= grid.yaw_range <= 0.1:
        raise InputError("yaw range", grid.yaw_range, "between 0 and 0.1 rad")
    if grid.yaw_steps < 1 or (grid.yaw_steps > 1 and grid.yaw_range == 0):
        raise InputError("yaw steps", grid.yaw_steps, "at least 1 (1 when the yaw range is 0)")
