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
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tramdyn.errors import InputError
from tramdyn.vehicle.parameters import carbody_keys

BODY_CARBODY = 0
BODY_BOGIE = 1
BODY_AXLE = 2
BODY_KIND_NAMES = ("carbody", "bogie", "axle")

ELEMENT_SPRING = 0
ELEMENT_ROTATIONAL = 1
ELEMENT_BUMPSTOP = 2

AXLE_SOLID = 0
AXLE_IRW = 1

#: coordinates of a body
DOF_X, DOF_Y, DOF_Z, DOF_ROLL, DOF_PITCH, DOF_YAW = range(6)
N_BODY_DOF = 6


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
    """
    layout = [str(m).upper() for m in spec["layout"]]
    _check_layout(layout)
    if load not in spec["loads"]:
        raise InputError("vehicle.load", load, "one of: " + ", ".join(spec["loads"]))
    n_axles = 2 * layout.count("A")
    default = spec.get("axles", "irw")
    if axle_types is None:
        types = [default] * n_axles
    elif isinstance(axle_types, str):
        types = [axle_types] * n_axles
    else:
        types = list(axle_types)
    if len(types) != n_axles or any(t not in ("solid", "irw") for t in types):
        raise InputError("axle types", types, f"'solid' or 'irw' for each of the {n_axles} axles")

    bodies = spec["bodies"]
    geometry = spec["geometry"]
    suspension = spec["suspension"]
    contact = spec["contact"]
    r0 = _v(contact, "nominal_radius")
    # the bodies key of each carbody: carbody_end for the first and the last when given
    keys = carbody_keys(layout, bodies.get("carbody_end") is not None)
    length = [_v(bodies, key, "length") for key in keys]
    payload = [_v(spec["loads"], load, key.replace("carbody_", "payload_")) for key in keys]

    kind, x0, mass, inertia, cg, names = [], [], [], [], [], []

    def add_body(
        k: int, x: float, m: float, inert: tuple[float, float, float], h: float, name: str
    ) -> int:
        kind.append(k)
        x0.append(x)
        mass.append(m)
        inertia.append(inert)
        cg.append(h)
        names.append(name)
        return len(kind) - 1

    # carbody centres from the front: the first carbody's centre is the vehicle reference
    centres = [0.0]
    for k in range(1, len(layout)):
        centres.append(centres[-1] - 0.5 * (length[k - 1] + length[k]))
    carbodies = []
    for k, key in enumerate(keys):
        m_empty = _v(bodies, key, "mass")
        ratio = (m_empty + payload[k]) / m_empty
        carbodies.append(
            add_body(
                BODY_CARBODY,
                centres[k],
                m_empty + payload[k],
                tuple(ratio * _v(bodies, key, f"{a}_inertia") for a in ("roll", "pitch", "yaw")),
                _v(bodies, key, "cg_height"),
                f"C{k + 1}",
            )
        )
    wheel_mass = _v(bodies, "wheel", "mass")
    wheel_spin_inertia = _v(bodies, "wheel", "spin_inertia")
    # the two wheels roll and yaw with their axle: each adds its own diametral inertia and its
    # mass at its lateral position (parallel-axis theorem)
    wheels_roll_yaw = 2.0 * (
        _v(bodies, "wheel", "diametral_inertia")
        + wheel_mass * _v(geometry, "wheel_semi_spacing") ** 2
    )
    wheelbase = _v(geometry, "wheelbase")
    bogie_offset = _v(geometry, "bogie_offset")
    bogies, axles, axle_bogie = [], [], []
    for k, module in enumerate(layout):
        if module != "A":
            continue
        number = len(bogies) + 1
        xb = centres[k] + bogie_offset
        bogies.append(
            add_body(
                BODY_BOGIE,
                xb,
                _v(bodies, "bogie", "mass"),
                tuple(_v(bodies, "bogie", f"{a}_inertia") for a in ("roll", "pitch", "yaw")),
                _v(bodies, "bogie", "cg_height"),
                f"B{number}",
            )
        )
        for a, sign in ((1, 1.0), (2, -1.0)):
            # the wheels move with the axle (translations, roll, yaw), their spin is separate
            axles.append(
                add_body(
                    BODY_AXLE,
                    xb + sign * 0.5 * wheelbase,
                    _v(bodies, "axle", "mass") + 2 * wheel_mass,
                    (
                        _v(bodies, "axle", "roll_inertia") + wheels_roll_yaw,
                        1.0,
                        _v(bodies, "axle", "yaw_inertia") + wheels_roll_yaw,
                    ),
                    r0,
                    f"B{number}A{a}",
                )
            )
            axle_bogie.append(bogies[-1])

    elements: list[tuple] = []

    def spring(name, i, pi, j, pj, k, c, kind_=ELEMENT_SPRING, clearance=0.0):
        elements.append((name, kind_, i, j, pi, pj, k, c, clearance))

    height = np.array(cg)
    # primary suspension: axle box springs at ±primary_semi_spacing, at axle height
    bp = _v(geometry, "primary_semi_spacing")
    prim = suspension["primary"]
    k_p = tuple(_v(prim, f"k{d}") for d in "xyz")
    c_p = tuple(_v(prim, f"c{d}") for d in "xyz")
    for axle, bogie in zip(axles, axle_bogie, strict=True):
        dx = x0[axle] - x0[bogie]
        for side, sign in (("L", 1.0), ("R", -1.0)):
            spring(
                f"primary {names[axle]}{side}",
                bogie,
                (dx, sign * bp, r0 - height[bogie]),
                axle,
                (0.0, sign * bp, 0.0),
                k_p,
                c_p,
            )
    # secondary suspension and the other bogie–carbody elements (module A)
    bs = _v(geometry, "secondary_semi_spacing")
    a_s = float(geometry.get("secondary_longitudinal_semi_spacing", {"value": 0.0})["value"])
    hs = _v(geometry, "secondary_height")
    sec = suspension["secondary"]
    n_sec = 2 if a_s == 0.0 else 4
    k_s = tuple(_v(sec, f"k{d}") * 2 / n_sec for d in "xyz")
    c_s = tuple(_v(sec, f"c{d}") * 2 / n_sec for d in "xyz")
    by = _v(geometry, "yaw_damper_semi_spacing")
    a_modules = [k for k, m in enumerate(layout) if m == "A"]
    for bogie, k in zip(bogies, a_modules, strict=True):
        car = carbodies[k]
        dx = x0[bogie] - x0[car]
        zb, zc = hs - height[bogie], hs - height[car]
        longitudinal = (0.0,) if a_s == 0.0 else (a_s, -a_s)
        for side, sign in (("L", 1.0), ("R", -1.0)):
            for ax in longitudinal:
                spring(
                    f"secondary {names[bogie]}{side}",
                    bogie,
                    (ax, sign * bs, zb),
                    car,
                    (dx + ax, sign * bs, zc),
                    k_s,
                    c_s,
                )
            spring(
                f"yaw damper {names[bogie]}{side}",
                bogie,
                (0.0, sign * by, zb),
                car,
                (dx, sign * by, zc),
                (0.0, 0.0, 0.0),
                (_v(suspension, "yaw_damper", "damping"), 0.0, 0.0),
            )
        spring(
            f"lateral damper {names[bogie]}",
            bogie,
            (0.0, 0.0, zb),
            car,
            (dx, 0.0, zc),
            (0.0, 0.0, 0.0),
            (0.0, _v(suspension, "lateral_damper", "damping"), 0.0),
        )
        spring(
            f"traction rod {names[bogie]}",
            bogie,
            (0.0, 0.0, zb),
            car,
            (dx, 0.0, zc),
            (_v(suspension, "traction_rod", "stiffness"), 0.0, 0.0),
            (_v(suspension, "traction_rod", "damping"), 0.0, 0.0),
        )
        spring(
            f"bump stop {names[bogie]}",
            bogie,
            (0.0, 0.0, zb),
            car,
            (dx, 0.0, zc),
            (0.0, _v(suspension, "bump_stop", "stiffness"), 0.0),
            (0.0, 0.0, 0.0),
            ELEMENT_BUMPSTOP,
            _v(suspension, "bump_stop", "clearance"),
        )
        spring(
            f"anti-roll bar {names[bogie]}",
            bogie,
            (0.0, 0.0, 0.0),
            car,
            (0.0, 0.0, 0.0),
            (_v(suspension, "anti_roll_bar", "roll_stiffness"), 0.0, 0.0),
            (0.0, 0.0, 0.0),
            ELEMENT_ROTATIONAL,
        )
    # articulations between neighbouring carbodies, at their common end
    art = suspension["articulation"]
    ha = _v(geometry, "articulation_height")
    k_t = _v(art, "translational_stiffness")
    c_t = _v(art, "translational_damping")
    k_r = tuple(_v(art, f"{a}_stiffness") for a in ("roll", "pitch", "yaw"))
    c_r = tuple(_v(art, f"{a}_damping") for a in ("roll", "pitch", "yaw"))
    for k in range(len(layout) - 1):
        front, rear = carbodies[k], carbodies[k + 1]
        spring(
            f"articulation C{k + 1}-C{k + 2}",
            front,
            (-0.5 * length[k], 0.0, ha - height[front]),
            rear,
            (0.5 * length[k + 1], 0.0, ha - height[rear]),
            (k_t, k_t, k_t),
            (c_t, c_t, c_t),
        )
        spring(
            f"articulation rotation C{k + 1}-C{k + 2}",
            front,
            (0.0, 0.0, 0.0),
            rear,
            (0.0, 0.0, 0.0),
            k_r,
            c_r,
            ELEMENT_ROTATIONAL,
        )

    n_axle = len(axles)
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
    axle_names = [names[a] for a in axles]
    resistance = spec.get("running_resistance", {})
    return VehicleModel(
        name=str(spec.get("name", "vehicle")),
        load=load,
        body_kind=np.array(kind, dtype=np.int64),
        body_x0=np.array(x0),
        body_mass=np.array(mass),
        body_inertia=np.array(inertia),
        body_cg_height=np.array(cg),
        body_names=names,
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
        bogie_names=[names[b] for b in bogies],
        bogie_body=np.array(bogies, dtype=np.int64),
        nominal_radius=r0,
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
        wheel_mass=wheel_mass,
        contact_damping_ratio=_v(contact, "damping_ratio"),
        extra={"length": sum(length), "layout": layout},
    )


def _check_layout(layout: list[str]) -> None:
    text = "".join(layout)
    allowed = "a sequence of A and B modules that starts and ends with A, no two B adjacent"
    if not text or set(text) - {"A", "B"} or text[0] != "A" or text[-1] != "A" or "BB" in text:
        raise InputError("layout", text, allowed)
