"""From a validated :class:`Scenario` to a ready :class:`Simulation` (track, vehicle, drive)."""

from __future__ import annotations

from tramdyn.errors import InputError
from tramdyn.scenarios.schema import Scenario
from tramdyn.sim.simulation import DriveSpec, Simulation, SolverSpec
from tramdyn.track.irregularity import Irregularity
from tramdyn.track.layout import Curve, Tangent, TrackLayout, Transition
from tramdyn.track.route import route_from_layout, route_from_spec

#: tangent behind the vehicle's last axle at the start, so every axle starts on the layout [m]
RUN_IN = 5.0


def vehicle_tree(name: str, layout: str | None = None, overrides: dict | None = None) -> dict:
    """The parameter tree of a vehicle name or YAML file.

    ``overrides`` (dotted keys of the tree, nested mappings allowed) replace values of the set
    (``VehicleParameters.with_values``); errors name ``vehicle.overrides.<key>``. ``layout``
    (modules front to rear, e.g. ``"ABA"``) replaces the set's own; the modified set is checked
    again, so a layout with modules B on a set without ``carbody_b`` data is refused naming
    ``vehicle.layout``.
    """
    from tramdyn.vehicle.parameters import load_vehicle, vehicle_from_mapping

    parameters = load_vehicle(name)
    if overrides:
        try:
            parameters = parameters.with_values(_flatten(overrides))
        except InputError as exc:  # name the scenario key the user wrote
            raise InputError(f"vehicle.overrides.{exc.field}", exc.value, exc.allowed) from None
    if layout is not None and "".join(parameters.layout) != layout:
        data = parameters.model_dump(mode="python", exclude_none=True)
        data["layout"] = layout
        try:
            parameters = vehicle_from_mapping(data)
        except InputError as exc:
            raise InputError(
                "vehicle.layout", layout,
                f"a layout {name} has the data for ({exc.field}: {exc.allowed})",
            ) from None
    return parameters.model_dump()


def build_simulation(scenario: Scenario) -> Simulation:
    from tramdyn.vehicle.model import build_vehicle

    mode = scenario.drive.mode
    program = None
    speed_profile = None
    if scenario.drive.speed_profile is not None:
        from tramdyn.drive.speed_profile import SpeedProfile

        speed_profile = SpeedProfile.from_spec(scenario.drive.speed_profile)
    if scenario.drive.driver_torque is not None:
        from tramdyn.drive.torque_program import torque_program_from_spec

        program = torque_program_from_spec(scenario.drive.driver_torque)
    # loaded in every mode: the modes without drives still spin the motors' rotors
    from tramdyn.drive.parameters import load_drive

    drive_parameters = load_drive(scenario.drive.parameters)
    overrides = _flatten(scenario.drive.edcs, "edcs.")
    overrides.update(_flatten(scenario.drive.overrides))
    if overrides:
        try:
            drive_parameters = drive_parameters.with_values(overrides)
        except InputError as exc:  # name the scenario key the user wrote
            field = exc.field if exc.field.startswith("drive.") else f"drive.{exc.field}"
            raise InputError(field, exc.value, exc.allowed) from None
    tree = vehicle_tree(
        scenario.vehicle.name, scenario.vehicle.layout, scenario.vehicle.overrides
    )
    if scenario.contact.friction is not None:
        tree["contact"]["friction"] = {"value": scenario.contact.friction}
    vehicle = build_vehicle(tree, scenario.vehicle.load, "solid" if mode == "solid" else "irw")
    # the vehicle reference (first carbody centre) starts where the last axle is RUN_IN metres
    # into the layout; the first axle is then `approach` metres before the curve
    x_axles = vehicle.body_x0[vehicle.axle_body]
    start = RUN_IN - float(x_axles.min())
    first_axle = start + float(x_axles.max())
    travel = scenario.speed * scenario.duration * (2.0 if scenario.variable_speed else 1.0)
    if speed_profile is not None:
        travel = max(scenario.speed, speed_profile.highest_limit) * scenario.duration
    needed = first_axle + travel + 50.0
    track = scenario.track
    route = route_from_spec(track)
    end_position = None
    if route is not None:
        # the leading axle starts at the route's start; the rest of the vehicle stands on the
        # tangent that continues the route backwards; the run ends at the route's end
        segments = None
        first_axle = route.start
        start = first_axle - float(x_axles.max())
        end_position = route.end
    elif track.curve is None:
        segments = [Tangent(needed)]
    else:
        curve = track.curve
        segments = [Tangent(first_axle + track.approach)]
        if curve.transition > 0:
            segments.append(Transition(curve.transition))
        segments.append(Curve(curve.radius, curve.length, curve.direction, curve.cant))
        if curve.transition > 0:
            segments.append(Transition(curve.transition))
        used = sum(getattr(s, "length", 0.0) for s in segments)
        segments.append(Tangent(max(needed - used, 50.0)))
    if route is None:
        layout = TrackLayout(segments)
        route = route_from_layout(layout)
    layout = route.layout
    irregularity_spec = track.irregularity
    if irregularity_spec.level == "none":
        irregularity = Irregularity.none(layout.end + 100.0)
    else:
        sample = Irregularity.from_erri(
            irregularity_spec.level,
            layout.length + 100.0,
            seed=irregularity_spec.seed,
            band=tuple(irregularity_spec.band),
        )
        # the sample (with its fade-in) starts half a metre ahead of the first axle: every
        # axle starts on perfect, level track (no rail motion), where the static equilibrium
        # is solved
        irregularity = Irregularity(
            first_axle + 0.5,
            sample.step,
            sample.table,
            source=sample.source,
            level=sample.level,
            seed=sample.seed,
            band=sample.band,
        )
    return Simulation(
        vehicle=vehicle,
        layout=layout,
        irregularity=irregularity,
        speed=scenario.speed,
        duration=scenario.duration,
        drive=DriveSpec(
            mode=mode, wheel_torque=scenario.drive.torque, program=program,
            parameters=drive_parameters, speed_profile=speed_profile,
        ),
        solver=SolverSpec(
            method=scenario.solver.method,
            time_step=scenario.solver.time_step,
            jacobian_interval=scenario.solver.jacobian_interval,
            output_rate=scenario.solver.output_rate,
            yq_limit=scenario.solver.yq_limit,
            yq_distance=scenario.solver.yq_distance,
            rtol=scenario.solver.rtol,
            atol_positions=scenario.solver.atol.positions,
            atol_velocities=scenario.solver.atol.velocities,
            atol_spins=scenario.solver.atol.spins,
            atol_drive=scenario.solver.atol.drive,
            atol_axle_vertical_velocities=scenario.solver.atol.axle_vertical_velocities,
            atol_axle_roll_velocities=scenario.solver.atol.axle_roll_velocities,
            atol_currents=scenario.solver.atol.currents,
            max_step=scenario.solver.max_step,
            position_column=scenario.solver.position_column,
        ),
        variable_speed=scenario.variable_speed or speed_profile is not None,
        start=start,
        end_position=end_position,
        route=route,
        creep_law=scenario.contact.creep_law,
        scenario=scenario.name,
        config=scenario.model_dump(),
    )


def _flatten(mapping: dict, prefix: str = "") -> dict:
    """{"a": {"b": 1}} -> {"a.b": 1}: nested ``--set`` keys become dotted parameter keys."""
    flat = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat
