"""Assembly of a tramcar from modules A and B into the plain arrays of the numba core.

Bodies
------
Every carbody, bogie frame and axle is a rigid body with six coordinates relative to its own
track-following frame (x forward along the track, y left, z up, canted with the track): x, y,
z, roll, pitch, yaw. The frame of body ``i`` stands at ``s_i = s + x0_i`` (``s`` the position of
the vehicle reference, the centre of the first carbody) and moves with the vehicle speed. Axles
do not pitch (their pitch is the spin); their spin is one coordinate for a solid axle, one per
wheel for independently rotating wheels (IRW) — the only thing the axle type changes.

Elements
--------
All connections are force elements between two bodies (the modules stay an ODE, the vehicle
stays data):

- ``ELEMENT_SPRING``: linear spring–damper in three directions between two attachment points
  (primary and secondary suspension, traction rod, lateral and yaw dampers, the translational
  part of the articulations between carbodies);
- ``ELEMENT_ROTATIONAL``: linear rotational spring–damper on the relative roll, pitch and yaw
  (anti-roll bar, the rotational part of the articulations);
- ``ELEMENT_BUMPSTOP``: lateral bump stop, zero force within the clearance, linear beyond.

The articulations between carbodies are stiff elastic bushings rather than kinematic joints:
each module keeps its own independent coordinates, any A/B sequence assembles by data, and the
stiffness (chosen so that the joint moves well under a millimetre) costs nothing in an
integrator whose step is set by the wheel–rail contact anyway.

Module A: a carbody on one bogie (secondary suspension, anti-roll bar, lateral damper, yaw
dampers, traction rod, bump stop between them); module B: a carbody hung between the two
neighbouring A carbodies by articulations at its ends.

Assembly (:func:`build_vehicle`): the carbodies of every module (``_add_carbodies``), the running
gear of each module A (``_add_running_gear``: bogie and two axles), the primary suspension of
every axle, the bogie-carbody elements of each module A (``_add_bogie_carbody_elements``) and
the articulations that hang each module B (and join neighbouring modules A) between its
neighbours (``_add_articulation``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tramdyn.errors import InputError
from tramdyn.vehicle.parameters import carbody_keys

BODY_CARBODY = 0
BODY_BOGIE = 1
BODY_AXLE = 2

ELEMENT_SPRING = 0
ELEMENT_ROTATIONAL = 1
ELEMENT_BUMPSTOP = 2

AXLE_SOLID = 0
AXLE_IRW = 1

#: coordinates of a body
DOF_X, DOF_Y, DOF_Z, DOF_ROLL, DOF_PITCH, DOF_YAW = range(6)


@dataclass
class VehicleModel:
    """A vehicle as plain arrays (SI units) plus the names that label its results."""

    name: str
    load: str
    # bodies
    body_kind: np.ndarray  #: (nb,) BODY_*
    body_x0: np.ndarray  #: (nb,) frame position relative to the vehicle reference [m]
    body_mass: np.ndarray  #: (nb,) [kg]
    body_inertia: np.ndarray  #: (nb, 3) roll, pitch, yaw [kg m^2]
    body_cg_height: np.ndarray  #: (nb,) above the rail top [m]
    body_names: list[str]
    # elements
    element_kind: np.ndarray  #: (ne,) ELEMENT_*
    element_bodies: np.ndarray  #: (ne, 2) body indices i, j
    element_points: np.ndarray  #: (ne, 2, 3) attachment points relative to each body's CG [m]
    element_stiffness: np.ndarray  #: (ne, 3) x, y, z [N/m] or roll, pitch, yaw [N m/rad]
    element_damping: np.ndarray  #: (ne, 3)
    element_clearance: np.ndarray  #: (ne,) bump-stop clearance [m]
    element_names: list[str]
    # axles and wheels
    axle_body: np.ndarray  #: (na,) body index of each axle
    axle_bogie: np.ndarray  #: (na,) body index of the bogie carrying it
    axle_type: np.ndarray  #: (na,) AXLE_SOLID / AXLE_IRW
    axle_spin: np.ndarray  #: (na, 2) spin coordinate of the left and the right wheel
    #: (na, 2) [kg m^2] of the wheels without motor rotors (solid: the axle's total on both);
    #: the simulation adds the drive set's rotors (:meth:`spin_inertia_with_rotors`)
    axle_spin_inertia: np.ndarray
    n_spin: int
    axle_names: list[str]
    wheel_names: list[str]  #: 2 per axle: left, right
    bogie_names: list[str]
    bogie_body: np.ndarray  #: (nbogie,) body index
    # wheel-rail set-up
    nominal_radius: float
    flange_back: float
    gauge: float
    gauge_height: float
    inclination: float
    wheel_profile: str
    rail_profile: str
    friction: float
    shear_modulus: float
    poisson: float
    running_resistance: tuple[float, float, float]
    wheel_mass: float
    #: normal damping ratio of every contact patch (0: elastic Hertz only, for hand-built models)
    contact_damping_ratio: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def n_bodies(self) -> int:
        return int(self.body_kind.size)

    @property
    def n_axles(self) -> int:
        return int(self.axle_body.size)

    @property
    def total_mass(self) -> float:
        return float(self.body_mass.sum())  # axle bodies carry their wheels

    def spin_inertia_with_rotors(self, rotor_inertia: float) -> np.ndarray:
        """(na, 2) spin inertia [kg m^2] with a hub-motor rotor of ``rotor_inertia`` turning with
        every wheel (a solid axle's one spin carries both wheels and both rotors)."""
        rotors = np.where(self.axle_type == AXLE_SOLID, 2.0, 1.0) * rotor_inertia
        return self.axle_spin_inertia + rotors[:, None]

    @property
    def length(self) -> float:
        return float(self.extra.get("length", 0.0))


def _v(tree: dict, *keys: str) -> float:
    """A plain SI float from the parameter tree (a leaf mapping with 'value', or a number)."""
    node = tree
    path = []
    for key in keys:
        path.append(key)
        if not isinstance(node, dict) or key not in node:
            raise InputError(".".join(path), "missing", "present in the vehicle parameters")
        node = node[key]
    if isinstance(node, dict):
        node = node["value"]
    return float(node)


def build_vehicle(
    spec: dict, load: str = "full", axle_types: str | list[str] | None = None
) -> VehicleModel:
    """Assemble the vehicle described by a parameter tree (see ``tramdyn/params/*.yaml``).

    ``axle_types``: "solid" or "irw" for every axle, or one per axle; default the file's.

    The order in which bodies and elements are added is the layout of the state and of the
    force sums of the right-hand side: every carbody front to rear, then each module A's bogie
    and axles; the primary suspension of every axle, then each module A's bogie-carbody
    elements, then the articulations between neighbouring carbodies (which carry the modules B).
    """
    layout = [str(m).upper() for m in spec["layout"]]
    _check_layout(layout)
    if load not in spec["loads"]:
        raise InputError("vehicle.load", load, "one of: " + ", ".join(spec["loads"]))
    types = _axle_types(spec, axle_types, 2 * layout.count("A"))
    parts = _Parts()
    carbodies, centres, length = _add_carbodies(parts, spec, layout, load)
    module_a = [k for k, m in enumerate(layout) if m == "A"]
    bogies, axles, axle_bogie = [], [], []
    for number, k in enumerate(module_a, start=1):
        bogie, pair = _add_running_gear(parts, spec, centres[k], number)
        bogies.append(bogie)
        axles.extend(pair)
        axle_bogie.extend((bogie, bogie))
    for axle, bogie in zip(axles, axle_bogie, strict=True):
        _add_primary_suspension(parts, spec, axle, bogie)
    for bogie, k in zip(bogies, module_a, strict=True):
        _add_bogie_carbody_elements(parts, spec, bogie, carbodies[k])
    for k in range(len(layout) - 1):
        _add_articulation(parts, spec, k, carbodies[k], carbodies[k + 1], length[k], length[k + 1])
    return _vehicle_model(spec, load, layout, parts, bogies, axles, axle_bogie, types, length)


def _axle_types(spec: dict, axle_types: str | list[str] | None, n_axles: int) -> list[str]:
    """"solid" or "irw" for each axle: the argument's, else the parameter set's."""
    if axle_types is None:
        types = [spec.get("axles", "irw")] * n_axles
    elif isinstance(axle_types, str):
        types = [axle_types] * n_axles
    else:
        types = list(axle_types)
    if len(types) != n_axles or any(t not in ("solid", "irw") for t in types):
        raise InputError("axle types", types, f"'solid' or 'irw' for each of the {n_axles} axles")
    return types


@dataclass
class _Parts:
    """Bodies and force elements in the order they are added (the rows of the model's arrays)."""

    kind: list[int] = field(default_factory=list)
    x0: list[float] = field(default_factory=list)
    mass: list[float] = field(default_factory=list)
    inertia: list[tuple[float, float, float]] = field(default_factory=list)
    cg: list[float] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    #: (name, kind, body i, body j, point on i, point on j, stiffness, damping, clearance)
    elements: list[tuple] = field(default_factory=list)

    def add_body(
        self, kind: int, x: float, m: float, inertia: tuple[float, float, float], h: float,
        name: str,
    ) -> int:
        """Add a body (frame position x, mass m, roll/pitch/yaw inertia, CG height h)."""
        self.kind.append(kind)
        self.x0.append(x)
        self.mass.append(m)
        self.inertia.append(inertia)
        self.cg.append(h)
        self.names.append(name)
        return len(self.kind) - 1

    def add_element(self, name, i, pi, j, pj, k, c, kind=ELEMENT_SPRING, clearance=0.0) -> None:
        """Add a force element between bodies i and j, attached at pi and pj (from each CG)."""
        self.elements.append((name, kind, i, j, pi, pj, k, c, clearance))


_ZERO = (0.0, 0.0, 0.0)
_ROLL_PITCH_YAW = ("roll", "pitch", "yaw")


# -- bodies ------------------------------------------------------------------------------------
def _add_carbodies(
    parts: _Parts, spec: dict, layout: list[str], load: str
) -> tuple[list[int], list[float], list[float]]:
    """Every carbody, front first, with its payload: (body indices, centres, lengths).

    The first carbody's centre is the vehicle reference; the others follow at half their
    lengths (each carbody's length includes its share of the joints).
    """
    bodies = spec["bodies"]
    # the bodies key of each carbody: carbody_end for the first and the last when given
    keys = carbody_keys(layout, bodies.get("carbody_end") is not None)
    length = [_v(bodies, key, "length") for key in keys]
    payload = [_v(spec["loads"], load, key.replace("carbody_", "payload_")) for key in keys]
    centres = [0.0]
    for k in range(1, len(layout)):
        centres.append(centres[-1] - 0.5 * (length[k - 1] + length[k]))
    carbodies = []
    for k, key in enumerate(keys):
        m_empty = _v(bodies, key, "mass")
        ratio = (m_empty + payload[k]) / m_empty  # the payload moves with the carbody
        inertia = tuple(ratio * _v(bodies, key, f"{a}_inertia") for a in _ROLL_PITCH_YAW)
        carbodies.append(
            parts.add_body(
                BODY_CARBODY, centres[k], m_empty + payload[k], inertia,
                _v(bodies, key, "cg_height"), f"C{k + 1}",
            )
        )
    return carbodies, centres, length


def _add_running_gear(
    parts: _Parts, spec: dict, carbody_centre: float, number: int
) -> tuple[int, tuple[int, int]]:
    """Module A's bogie ``B<number>`` and its two axles (A1 leading): (bogie, (axle, axle))."""
    bodies, geometry = spec["bodies"], spec["geometry"]
    xb = carbody_centre + _v(geometry, "bogie_offset")
    bogie = parts.add_body(
        BODY_BOGIE, xb, _v(bodies, "bogie", "mass"),
        tuple(_v(bodies, "bogie", f"{a}_inertia") for a in _ROLL_PITCH_YAW),
        _v(bodies, "bogie", "cg_height"), f"B{number}",
    )
    wheel_mass = _v(bodies, "wheel", "mass")
    # the two wheels roll and yaw with their axle: each adds its own diametral inertia and its
    # mass at its lateral position (parallel-axis theorem)
    wheels_roll_yaw = 2.0 * (
        _v(bodies, "wheel", "diametral_inertia")
        + wheel_mass * _v(geometry, "wheel_semi_spacing") ** 2
    )
    wheelbase = _v(geometry, "wheelbase")
    axles = []
    for a, sign in ((1, 1.0), (2, -1.0)):
        # the wheels move with the axle (translations, roll, yaw), their spin is separate
        inertia = (
            _v(bodies, "axle", "roll_inertia") + wheels_roll_yaw,
            1.0,
            _v(bodies, "axle", "yaw_inertia") + wheels_roll_yaw,
        )
        axles.append(
            parts.add_body(
                BODY_AXLE, xb + sign * 0.5 * wheelbase,
                _v(bodies, "axle", "mass") + 2 * wheel_mass, inertia,
                _v(spec["contact"], "nominal_radius"), f"B{number}A{a}",
            )
        )
    return bogie, (axles[0], axles[1])


# -- elements ----------------------------------------------------------------------------------
def _add_primary_suspension(parts: _Parts, spec: dict, axle: int, bogie: int) -> None:
    """The axle-box springs of one axle: one each side at ±primary_semi_spacing, at axle
    height."""
    bp = _v(spec["geometry"], "primary_semi_spacing")
    prim = spec["suspension"]["primary"]
    k_p = tuple(_v(prim, f"k{d}") for d in "xyz")
    c_p = tuple(_v(prim, f"c{d}") for d in "xyz")
    r0 = _v(spec["contact"], "nominal_radius")
    dx = parts.x0[axle] - parts.x0[bogie]
    for side, sign in (("L", 1.0), ("R", -1.0)):
        parts.add_element(
            f"primary {parts.names[axle]}{side}",
            bogie, (dx, sign * bp, r0 - parts.cg[bogie]),
            axle, (0.0, sign * bp, 0.0),
            k_p, c_p,
        )


def _add_bogie_carbody_elements(parts: _Parts, spec: dict, bogie: int, car: int) -> None:
    """Module A's secondary suspension and the other elements between its bogie and carbody:
    yaw dampers, lateral damper, traction rod, lateral bump stop, anti-roll bar."""
    geometry, suspension = spec["geometry"], spec["suspension"]
    bs = _v(geometry, "secondary_semi_spacing")
    a_s = float(geometry.get("secondary_longitudinal_semi_spacing", {"value": 0.0})["value"])
    hs = _v(geometry, "secondary_height")
    sec = suspension["secondary"]
    n_sec = 2 if a_s == 0.0 else 4  # the set's values are per side: shared by the springs
    k_s = tuple(_v(sec, f"k{d}") * 2 / n_sec for d in "xyz")
    c_s = tuple(_v(sec, f"c{d}") * 2 / n_sec for d in "xyz")
    by = _v(geometry, "yaw_damper_semi_spacing")
    name = parts.names[bogie]
    dx = parts.x0[bogie] - parts.x0[car]
    zb, zc = hs - parts.cg[bogie], hs - parts.cg[car]
    longitudinal = (0.0,) if a_s == 0.0 else (a_s, -a_s)
    for side, sign in (("L", 1.0), ("R", -1.0)):
        for ax in longitudinal:
            parts.add_element(
                f"secondary {name}{side}",
                bogie, (ax, sign * bs, zb), car, (dx + ax, sign * bs, zc), k_s, c_s,
            )
        parts.add_element(
            f"yaw damper {name}{side}",
            bogie, (0.0, sign * by, zb), car, (dx, sign * by, zc),
            _ZERO, (_v(suspension, "yaw_damper", "damping"), 0.0, 0.0),
        )
    # at the bogie centre and the secondary height, each in one direction
    rod, stop = suspension["traction_rod"], suspension["bump_stop"]
    centred = (
        ("lateral damper", _ZERO, (0.0, _v(suspension, "lateral_damper", "damping"), 0.0),
         ELEMENT_SPRING, 0.0),
        ("traction rod", (_v(rod, "stiffness"), 0.0, 0.0), (_v(rod, "damping"), 0.0, 0.0),
         ELEMENT_SPRING, 0.0),
        ("bump stop", (0.0, _v(stop, "stiffness"), 0.0), _ZERO,
         ELEMENT_BUMPSTOP, _v(stop, "clearance")),
    )
    for label, k, c, kind, clearance in centred:
        parts.add_element(
            f"{label} {name}", bogie, (0.0, 0.0, zb), car, (dx, 0.0, zc), k, c, kind, clearance
        )
    parts.add_element(
        f"anti-roll bar {name}",
        bogie, _ZERO, car, _ZERO,
        (_v(suspension, "anti_roll_bar", "roll_stiffness"), 0.0, 0.0), _ZERO,
        ELEMENT_ROTATIONAL,
    )


def _add_articulation(
    parts: _Parts, spec: dict, k: int, front: int, rear: int, front_length: float,
    rear_length: float,
) -> None:
    """The joint between carbodies k + 1 and k + 2 (numbered from 1), at their common end: a
    stiff bushing, translational and rotational."""
    art = spec["suspension"]["articulation"]
    ha = _v(spec["geometry"], "articulation_height")
    k_t = _v(art, "translational_stiffness")
    c_t = _v(art, "translational_damping")
    pair = f"C{k + 1}-C{k + 2}"
    parts.add_element(
        f"articulation {pair}",
        front, (-0.5 * front_length, 0.0, ha - parts.cg[front]),
        rear, (0.5 * rear_length, 0.0, ha - parts.cg[rear]),
        (k_t, k_t, k_t), (c_t, c_t, c_t),
    )
    parts.add_element(
        f"articulation rotation {pair}",
        front, _ZERO, rear, _ZERO,
        tuple(_v(art, f"{a}_stiffness") for a in _ROLL_PITCH_YAW),
        tuple(_v(art, f"{a}_damping") for a in _ROLL_PITCH_YAW),
        ELEMENT_ROTATIONAL,
    )


# -- the model ---------------------------------------------------------------------------------
def _spin_coordinates(types: list[str], wheel_spin_inertia: float):
    """(axle_type, axle_spin, spin inertia, n_spin): one spin coordinate per solid axle (both
    wheels and their inertia on it), one per wheel of an IRW axle."""
    n_axle = len(types)
    axle_type = np.array([AXLE_SOLID if t == "solid" else AXLE_IRW for t in types])
    axle_spin = np.zeros((n_axle, 2), dtype=np.int64)
    spin_inertia = np.zeros((n_axle, 2))
    n_spin = 0
    for a in range(n_axle):
        if axle_type[a] == AXLE_SOLID:
            axle_spin[a] = (n_spin, n_spin)
            spin_inertia[a] = 2 * wheel_spin_inertia
            n_spin += 1
        else:
            axle_spin[a] = (n_spin, n_spin + 1)
            spin_inertia[a] = wheel_spin_inertia
            n_spin += 2
    return axle_type, axle_spin, spin_inertia, n_spin


def _vehicle_model(
    spec: dict, load: str, layout: list[str], parts: _Parts, bogies: list[int],
    axles: list[int], axle_bogie: list[int], types: list[str], length: list[float],
) -> VehicleModel:
    """The arrays of the assembled parts, the wheel-rail set-up and the result labels."""
    contact = spec["contact"]
    elements = parts.elements
    axle_type, axle_spin, spin_inertia, n_spin = _spin_coordinates(
        types, _v(spec["bodies"], "wheel", "spin_inertia")
    )
    axle_names = [parts.names[a] for a in axles]
    resistance = spec.get("running_resistance", {})
    return VehicleModel(
        name=str(spec.get("name", "vehicle")),
        load=load,
        body_kind=np.array(parts.kind, dtype=np.int64),
        body_x0=np.array(parts.x0),
        body_mass=np.array(parts.mass),
        body_inertia=np.array(parts.inertia),
        body_cg_height=np.array(parts.cg),
        body_names=parts.names,
        element_kind=np.array([e[1] for e in elements], dtype=np.int64),
        element_bodies=np.array([(e[2], e[3]) for e in elements], dtype=np.int64),
        element_points=np.array([(e[4], e[5]) for e in elements], dtype=float),
        element_stiffness=np.array([e[6] for e in elements], dtype=float),
        element_damping=np.array([e[7] for e in elements], dtype=float),
        element_clearance=np.array([e[8] for e in elements], dtype=float),
        element_names=[e[0] for e in elements],
        axle_body=np.array(axles, dtype=np.int64),
        axle_bogie=np.array(axle_bogie, dtype=np.int64),
        axle_type=axle_type,
        axle_spin=axle_spin,
        axle_spin_inertia=spin_inertia,
        n_spin=n_spin,
        axle_names=axle_names,
        wheel_names=[f"{a}{s}" for a in axle_names for s in ("L", "R")],
        bogie_names=[parts.names[b] for b in bogies],
        bogie_body=np.array(bogies, dtype=np.int64),
        nominal_radius=_v(contact, "nominal_radius"),
        flange_back=_v(contact, "flange_back"),
        gauge=_v(contact, "gauge"),
        gauge_height=_v(contact, "gauge_height"),
        inclination=_v(contact, "inclination"),
        wheel_profile=str(spec["profiles"]["wheel"]),
        rail_profile=str(spec["profiles"]["rail"]),
        friction=_v(contact, "friction"),
        shear_modulus=_v(contact, "shear_modulus"),
        poisson=_v(contact, "poisson"),
        running_resistance=tuple(
            float(resistance.get(k, {"value": 0.0})["value"]) for k in ("a", "b", "c")
        ),
        wheel_mass=_v(spec["bodies"], "wheel", "mass"),
        contact_damping_ratio=_v(contact, "damping_ratio"),
        extra={"length": sum(length), "layout": layout},
    )


def _check_layout(layout: list[str]) -> None:
    text = "".join(layout)
    allowed = "a sequence of A and B modules that starts and ends with A, no two B adjacent"
    if not text or set(text) - {"A", "B"} or text[0] != "A" or text[-1] != "A" or "BB" in text:
        raise InputError("layout", text, allowed)
