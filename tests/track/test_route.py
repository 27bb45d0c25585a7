"""Routes (tramdyn.track.route): the segment list against closed forms (tangent – clothoid –
arc – clothoid – reverse arc), an independent ODE reference, curvature CSV, polylines through
the smoothing spline, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import fresnel

from tramdyn.errors import InputError
from tramdyn.track.layout import TRACK_BASE
from tramdyn.track.route import (
    MIN_RADIUS,
    route_from_csv,
    route_from_items,
    route_from_polyline,
)

# tangent A, left curve R1 (arc L1) with transitions T, reverse right curve R2 (arc L2) with
# transitions T directly after it, tangent B
A, R1, L1, R2, L2, T, B = 40.0, 120.0, 50.0, 80.0, 30.0, 20.0, 25.0
CANT = 0.06  # superelevation of the first curve [m]
ITEMS = [
    {"tangent": A},
    {"curve": {"radius": R1, "length": L1, "direction": "left", "cant": CANT, "transition": T}},
    {"curve": {"radius": R2, "length": L2, "direction": "right", "transition": T}},
    {"tangent": B},
]
K1, K2 = 1.0 / R1, -1.0 / R2
# boundaries: entry clothoid, arc 1, joint clothoid (2 T, K1 -> K2), arc 2, exit clothoid
S_ENTRY, S_ARC1 = A, A + T
S_JOINT = S_ARC1 + L1
S_ARC2 = S_JOINT + 2 * T
S_EXIT = S_ARC2 + L2
S_TANGENT = S_EXIT + T
S_END = S_TANGENT + B


@pytest.fixture(scope="module")
def route():
    return route_from_items(ITEMS)


def test_segment_table_and_length(route):
    kinds = [(g.kind, g.start, g.end) for g in route.segments]
    assert kinds == [
        ("tangent", 0.0, A), ("transition", S_ENTRY, S_ARC1), ("curve", S_ARC1, S_JOINT),
        ("transition", S_JOINT, S_ARC2), ("curve", S_ARC2, S_EXIT),
        ("transition", S_EXIT, S_TANGENT), ("tangent", S_TANGENT, S_END),
    ]
    assert route.length == pytest.approx(S_END)
    assert [g.radius for g in route.segments if g.kind == "curve"] == [R1, R2]


def test_curvature_is_the_closed_form_everywhere(route):
    s = np.linspace(-5.0, S_END + 5.0, 2001)
    expected = np.select(
        [s < S_ENTRY, s < S_ARC1, s < S_JOINT, s < S_ARC2, s < S_EXIT, s < S_TANGENT],
        [0.0 * s, K1 * (s - S_ENTRY) / T, K1 + 0.0 * s,
         K1 + (K2 - K1) * (s - S_JOINT) / (2 * T), K2 + 0.0 * s, K2 * (1 - (s - S_EXIT) / T)],
        0.0,
    )
    np.testing.assert_allclose(route.layout.state(s).curvature, expected, rtol=0, atol=1e-15)
    # the joint clothoid passes zero where the linear curvature does: the inflection point
    inflection = S_JOINT + 2 * T * K1 / (K1 - K2)
    assert abs(route.layout.state(inflection).curvature) < 1e-15


def test_entry_clothoid_heading_and_offset_closed_forms(route):
    """Clothoid from the tangent: heading u²/(2 R L); offset the Fresnel integrals, whose
    leading terms are y = u³/(6 R L), x = u − u⁵/(40 R² L²)."""
    u = np.linspace(0.0, T, 41)
    state = route.layout.state(S_ENTRY + u)
    np.testing.assert_allclose(state.heading, u**2 / (2 * R1 * T), rtol=1e-13, atol=1e-16)
    scale = math.sqrt(math.pi * R1 * T)
    fresnel_s, fresnel_c = fresnel(u / scale)
    np.testing.assert_allclose(state.x - A, scale * fresnel_c, rtol=0, atol=1e-11)
    np.testing.assert_allclose(state.y, scale * fresnel_s, rtol=0, atol=1e-11)
    # the series' first terms, within the size of their next term
    rl = R1 * T
    assert np.all(np.abs(state.y - u**3 / (6 * rl)) <= u**7 / (336 * rl**3) * 1.01 + 1e-15)
    assert np.all(np.abs(state.x - A - (u - u**5 / (40 * rl**2))) <= u**9 / (3456 * rl**4) + 1e-12)


def test_cant_ramps_linearly_on_the_transitions(route):
    bank = math.asin(CANT / TRACK_BASE)
    s = np.array([S_ENTRY, S_ENTRY + T / 2, S_ARC1 + 1.0, S_JOINT + T, S_ARC2 + 1.0])
    # left curve: outer (right) rail up, cant angle < 0; the reverse curve has no cant
    np.testing.assert_allclose(route.layout.state(s).cant, [0, -bank / 2, -bank, -bank / 2, 0],
                               atol=1e-15)


def test_heading_of_arcs_and_joint_closed_forms(route):
    h_arc1 = T / (2 * R1)
    s = S_ARC1 + np.linspace(0, L1, 11)
    np.testing.assert_allclose(route.layout.state(s).heading, h_arc1 + (s - S_ARC1) / R1,
                               rtol=1e-14)
    h_joint = h_arc1 + L1 / R1
    u = np.linspace(0, 2 * T, 21)
    expected = h_joint + K1 * u + (K2 - K1) * u**2 / (4 * T)
    np.testing.assert_allclose(route.layout.state(S_JOINT + u).heading, expected, rtol=1e-14)
    h_arc2 = h_joint + T * (K1 + K2)
    s = S_ARC2 + np.linspace(0, L2, 11)
    np.testing.assert_allclose(route.layout.state(s).heading, h_arc2 + K2 * (s - S_ARC2),
                               rtol=1e-13)
    final = h_arc2 + K2 * L2 + K2 * T / 2
    assert route.layout.state(S_END + 10.0).heading == pytest.approx(final, rel=1e-13)


def test_reverse_curve_heading_and_position_are_continuous(route):
    boundaries = np.array([g.start for g in route.segments[1:]])
    eps = 1e-7
    before = route.layout.state(boundaries - eps)
    after = route.layout.state(boundaries + eps)
    for name in ("heading", "x", "y"):
        jump = np.abs(getattr(after, name) - getattr(before, name))
        assert np.all(jump < 3e-7), (name, jump)
    # ... and so is the curvature at the reverse joint (it has a transition)
    assert np.all(np.abs(after.curvature - before.curvature) < 1e-9)


def test_plan_view_matches_an_independent_ode_integration(route):
    def rates(s, y):
        kappa = float(route.layout.state(s).curvature)
        return [math.cos(y[2]), math.sin(y[2]), kappa]

    points = np.array([g.end for g in route.segments])
    solution = solve_ivp(rates, (0.0, S_END), [0.0, 0.0, 0.0], t_eval=points, rtol=1e-11,
                         atol=1e-11, max_step=0.5)
    state = route.layout.state(points)
    np.testing.assert_allclose(state.x, solution.y[0], atol=1e-7)
    np.testing.assert_allclose(state.y, solution.y[1], atol=1e-7)
    np.testing.assert_allclose(state.heading, solution.y[2], atol=1e-9)


def test_compound_curve_joins_with_one_clothoid():
    route = route_from_items([
        {"curve": {"radius": 300, "length": 20, "transition": 10}},
        {"curve": {"radius": 100, "length": 20, "transition": 5}},
    ])
    assert [g.kind for g in route.segments] == [
        "transition", "curve", "transition", "curve", "transition"]
    joint = route.segments[2]
    assert (joint.start, joint.end) == (30.0, 45.0)
    curvature = route.layout.state(np.array([30.0, 37.5, 45.0])).curvature
    np.testing.assert_allclose(curvature, [1 / 300, 0.5 * (1 / 300 + 1 / 100), 1 / 100])


def test_curves_without_transition_give_a_curvature_step():
    route = route_from_items([{"curve": {"radius": 50, "length": 10}},
                              {"curve": {"radius": 40, "length": 10, "direction": "right"}}])
    assert [g.kind for g in route.segments] == ["curve", "curve"]
    np.testing.assert_allclose(route.layout.state(np.array([5.0, 10.0])).curvature,
                               [1 / 50, -1 / 40])


# -- curvature CSV ------------------------------------------------------------------------


def test_csv_route_is_linear_between_rows(tmp_path):
    path = tmp_path / "route.csv"
    path.write_text("s [m],curvature [1/m],cant [m]\n0,0,0\n20,0,0\n40,0.01,0.05\n90,0.01,0.05\n"
                    "110,0,0\n130,0,0\n")
    route = route_from_csv(path)
    assert (route.start, route.end) == (0.0, 130.0)
    state = route.layout.state(np.array([10.0, 30.0, 60.0, 100.0]))
    np.testing.assert_allclose(state.curvature, [0.0, 0.005, 0.01, 0.005], atol=1e-15)
    bank = math.asin(0.05 / TRACK_BASE)
    np.testing.assert_allclose(state.cant, [0.0, -bank / 2, -bank, -bank / 2], atol=1e-15)
    # the same geometry as the segment list: tangent 20, clothoid 20, arc 50, clothoid 20, 20
    reference = route_from_items([
        {"tangent": 20},
        {"curve": {"radius": 100, "length": 50, "cant": 0.05, "transition": 20}},
        {"tangent": 20},
    ])
    s = np.linspace(0, 130, 27)
    for name in ("heading", "x", "y", "cant"):
        np.testing.assert_allclose(getattr(route.layout.state(s), name),
                                   getattr(reference.layout.state(s), name), atol=1e-9)


def test_csv_header_without_units_and_without_cant(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("s,curvature\n100,0\n150,-0.02\n200,-0.02\n")
    route = route_from_csv(path)
    assert route.start == 100.0
    assert route.layout.state(175.0).curvature == pytest.approx(-0.02)
    assert route.layout.state(175.0).cant == 0.0


# -- polylines ----------------------------------------------------------------------------


def tangent_arc_tangent(radius, a, arc, b, spacing=1.0, turn=1.0):
    """Points every ``spacing`` metres along tangent a, arc (turn +1 left), tangent b."""
    s = np.arange(0.0, a + arc + b + 1e-9, spacing)
    phi_end = arc / radius
    x = np.empty_like(s)
    y = np.empty_like(s)
    for i, si in enumerate(s):
        if si <= a:
            x[i], y[i] = si, 0.0
        elif si <= a + arc:
            phi = (si - a) / radius
            x[i], y[i] = a + radius * math.sin(phi), radius * (1 - math.cos(phi))
        else:
            d = si - a - arc
            x[i] = a + radius * math.sin(phi_end) + d * math.cos(phi_end)
            y[i] = radius * (1 - math.cos(phi_end)) + d * math.sin(phi_end)
    return x, turn * y


def write_points(path, x, y):
    rows = (f"{float(u)!r},{float(v)!r}" for u, v in zip(x, y, strict=True))
    path.write_text("x [m],y [m]\n" + "\n".join(rows))
    return path


@pytest.mark.parametrize("radius, turn", [(100.0, 1.0), (25.0, -1.0), (400.0, 1.0)])
def test_polyline_every_metre_gives_the_arc_curvature_within_3_percent(tmp_path, radius, turn):
    a, arc, b = 60.0, min(120.0, 1.2 * math.pi * radius / 2), 60.0
    x, y = tangent_arc_tangent(radius, a, arc, b, turn=turn)
    route = route_from_polyline(write_points(tmp_path / "line.csv", x, y))
    smoothing = route.smoothing_length
    profile = route.profile(0.5)
    s, curvature = profile["s"], profile["curvature"]
    inside = (s > a + smoothing) & (s < a + arc - smoothing)
    assert inside.sum() > 20
    relative = np.abs(curvature[inside] * radius * turn - 1.0)
    assert relative.max() < 0.03, relative.max()
    tangents = (s < a - smoothing) | (s > a + arc + smoothing)
    assert np.abs(curvature[tangents]).max() < 0.03 / radius
    # heading turns by the arc's angle; the length is the line's within 0.2 % (the smoothing
    # rounds the corners of the curvature steps: 13 cm shorter at R 25 m)
    assert profile["heading"][-1] == pytest.approx(turn * arc / radius, abs=2e-3)
    assert route.length == pytest.approx(a + arc + b, rel=2e-3)


def test_polyline_keeps_the_map_coordinates_and_heading(tmp_path):
    x, y = tangent_arc_tangent(80.0, 40.0, 60.0, 40.0, spacing=2.0)
    angle = 0.7
    xr = 1000.0 + x * math.cos(angle) - y * math.sin(angle)
    yr = -500.0 + x * math.sin(angle) + y * math.cos(angle)
    route = route_from_polyline(write_points(tmp_path / "map.csv", xr, yr))
    profile = route.profile(1.0)
    assert profile["heading"][0] == pytest.approx(angle, abs=1e-3)
    assert (profile["x"][0], profile["y"][0]) == pytest.approx((1000.0, -500.0), abs=0.01)
    # the derived line passes within a few centimetres of every given point
    plan = np.column_stack([profile["x"], profile["y"]])
    distance = np.min(np.hypot(*(plan[:, None, :] - route.points[None, :, :]).T), axis=1)
    assert distance.max() < 0.05


# -- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize("items, field", [
    ([{"tangent": -5.0}], "track.route[0].tangent"),
    ([{"tangent": 10}, {"curve": {"radius": 8.0, "length": 20}}], "track.route[1].curve.radius"),
    ([{"curve": {"radius": 50.0, "length": -1}}], "track.route[0].curve.length"),
    ([{"curve": {"radius": 50.0, "length": 10, "cant": 0.05}}],
     "track.route[0].curve.transition"),
    ([{"curve": {"radius": 50.0}}], "track.route[0].curve.length"),
    ([{"curve": {"radius": 50.0, "length": 10, "radiuss": 3}}], "track.route[0].curve.radiuss"),
    ([{"bend": 10}], "track.route[0]"),
    ([], "track.route"),
])
def test_bad_segments_name_the_field(items, field):
    with pytest.raises(InputError) as info:
        route_from_items(items)
    assert info.value.field == field
    assert "\n" not in str(info.value)


def test_radius_bound_is_the_curve_shorthand_s():
    route_from_items([{"curve": {"radius": MIN_RADIUS, "length": 5}}])


def test_csv_s_not_increasing_is_refused(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("s,curvature,cant\n0,0,0\n10,0.01,0\n10,0.01,0\n")
    with pytest.raises(InputError, match=r"bad\.csv s = '10 m at line 4 .*strictly increasing"):
        route_from_csv(path)


@pytest.mark.parametrize("text, needle", [
    ("s,curvature\n0,0\n10,0.2\n", "radius >= 10 m"),
    ("s,curvature,cant\n0,0.01,0.3\n10,0.01,0.3\n", "0 ... 0.2 m"),
    ("s,curvature,cant\n0,0,0.02\n10,0.01,0.02\n", "0 where the curvature is 0"),
    ("s [km],curvature\n0,0\n1,0\n", "unit of s"),
    ("s,radius\n0,0\n", "a column among"),
    ("s,curvature\n0,0\n10,x\n", "line 3"),
])
def test_bad_csv_routes(tmp_path, text, needle):
    path = tmp_path / "r.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=needle):
        route_from_csv(path)


def test_polyline_with_a_kink_is_refused(tmp_path):
    x = np.concatenate([np.arange(0.0, 30.0), np.full(30, 29.0)])
    y = np.concatenate([np.zeros(30), np.arange(1.0, 31.0)])
    with pytest.raises(InputError, match=r"line 31 = 'a turn of 90\.0 deg.*kink"):
        route_from_polyline(write_points(tmp_path / "kink.csv", x, y))


def test_polyline_with_a_duplicated_point_is_refused(tmp_path):
    x, y = tangent_arc_tangent(100.0, 20.0, 20.0, 20.0)
    x = np.insert(x, 10, x[10])
    y = np.insert(y, 10, y[10])
    with pytest.raises(InputError, match=r"line 13 = '\(10, 0\).*duplicated point"):
        route_from_polyline(write_points(tmp_path / "twice.csv", x, y))


def test_polyline_sharper_than_the_smallest_radius_is_refused(tmp_path):
    x, y = tangent_arc_tangent(6.0, 20.0, 8.0, 20.0, spacing=0.5)
    with pytest.raises(InputError, match="radius >= 10 m after smoothing"):
        route_from_polyline(write_points(tmp_path / "tight.csv", x, y))
