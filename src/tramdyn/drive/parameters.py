"""Drive parameter sets: wheel-hub PMSM, inverter, DCS, ESCS and EDCS settings from YAML.

A drive set (``src/tramdyn/params/drive-*.yaml``; the packaged one is ``drive-hub-motor``) is a
tree whose leaves are ``{value, unit, source}`` like the vehicle sets (the leaf types and
their checks are shared: :mod:`tramdyn.params.types`), plus a few settings ``{value, source}``
whose value is a word or a flag (``edcs.switching: step``).

:func:`load_drive` reads a packaged set by name or a YAML file by path and returns a frozen
:class:`DriveParameters`; a bad value gives one :class:`~tramdyn.errors.InputError` naming the
dotted key (``escs.kp``), the value and what is allowed. Checks beyond the ranges of the single
leaves: the torque limit is reachable within the current limit, the back-EMF at the design top
speed fits the voltage limit with i_d = 0, the EDCS torque threshold is below twice the ESCS
output limit (the largest request difference an axle can show), at least one ESCS gain is
positive.

The kernels take plain float64 arrays: :meth:`DriveParameters.drive_array` (PMSM + DCS,
indices ``P_*`` of :mod:`tramdyn.drive.dcs`), :meth:`~DriveParameters.escs_array` (``E_*`` of
:mod:`tramdyn.drive.escs`) and :meth:`~DriveParameters.edcs_array` (``C_*`` of
:mod:`tramdyn.drive.edcs`). Per-unit bases of the current controllers: ``dcs.base_current`` and
``dcs.base_voltage`` (docs/drive.md).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError, model_validator

from tramdyn.errors import InputError
from tramdyn.params.reading import (
    YAML_SUFFIXES,
    packaged_names,
    packaged_text,
    read_text,
    yaml_mapping,
)

# the leaf types and checks of every parameter file of the project
from tramdyn.params.types import (
    AngularSpeed,
    Current,
    DocumentedSet,
    Inductance,
    Inertia,
    InertiaGain,
    Length,
    MagnetFlux,
    Node,
    PolePairs,
    PositiveFactor,
    Power,
    Rate,
    RateNotNegative,
    Resistance,
    RotationalDamping,
    RotationalStiffness,
    Setting,
    Speed,
    TimeNotNegative,
    TimePositive,
    Torque,
    Voltage,
    bad,
    choice,
    collect_leaves,
    did_you_mean,
    flag,
    input_error,
    parameter_table,
)

__all__ = [
    "DEFAULT_DRIVE",
    "DriveParameters",
    "Setting",
    "drive_from_mapping",
    "drive_names",
    "drive_parameter_table",
    "load_drive",
]

#: the packaged drive set
DEFAULT_DRIVE = "drive-hub-motor"
#: packaged drive sets are the files params/drive-*.yaml
_DRIVE_PREFIX = "drive-"
SWITCHING_MODES = ("step", "smooth")
AVERAGE_KINDS = ("signed", "absolute")
CRITERIA = ("paper", "improved", "tolerant")


class Motor(Node):
    """Wheel-hub PMSM (paper eq. 2, L_d = L_q = L_s) and its drive's limits."""

    resistance: Resistance  #: R_s [ohm]
    inductance: Inductance  #: L_s [H]
    magnet_flux: MagnetFlux  #: psi_m [Wb]
    pole_pairs: PolePairs  #: n
    #: [kg m^2], adds to every wheel's spin inertia in every mode (the vehicle set's
    #: bodies.wheel.spin_inertia is the wheel without it)
    rotor_inertia: Inertia
    #: [W] the rating the torque limit is derived from (documentation: no power limit is
    #: modelled)
    continuous_power: Power
    torque_limit: Torque  #: |T_ref| saturation [N m]
    current_limit: Current  #: |i_q,ref| saturation [A], magnitude in the (d, q) frame


class Inverter(Node):
    dc_link_voltage: Voltage  #: [V]; voltage limit |v_dq| = V_dc / sqrt(2) (docs/drive.md)


class Dcs(Node):
    """Current controllers (per unit) of the vector control."""

    base_current: Current
    base_voltage: Voltage
    kp: PositiveFactor  #: [pu voltage / pu current]
    ki: RateNotNegative  #: [pu voltage / (pu current s)]
    tracking_time: TimePositive  #: back-calculation anti-windup time constant [s]
    decoupling: flag()  #: feed-forward of back-EMF and cross-coupling terms


class Escs(Node):
    """Electric-shaft PID on the speed difference of an axle's wheels."""

    kp: RotationalDamping  #: [N m s/rad]: a virtual torsional damper
    ki: RotationalStiffness  #: [N m/rad]: a virtual torsional spring (the integral of the speed
    # difference is the relative twist of the two wheels)
    kd: InertiaGain  #: [N m s^2/rad]
    derivative_filter_time: TimePositive  #: first-order filter of the derivative [s]
    tracking_time: TimePositive  #: anti-windup back-calculation time constant [s]
    #: D / motor.torque_limit: the shaft's output dT (its request) lies within +-D
    output_range: PositiveFactor


class Edcs(Node):
    """Switching logic of one bogie (paper sections 4.3 and 5)."""

    torque_threshold: Torque
    hold_time: TimeNotNegative
    switch_off_time: TimeNotNegative
    switch_on_time: TimeNotNegative
    average_window: TimePositive
    speed_threshold: AngularSpeed
    switching: choice(SWITCHING_MODES)
    ramp_rate: Rate  #: authority change per second in the smooth mode [1/s]
    average: choice(AVERAGE_KINDS)
    #: switch-on rule: the paper's moving average, or 'improved' (below the threshold for
    #: tangent_time, averaged over tangent_window; tramdyn.drive.edcs)
    criterion: choice(CRITERIA)
    tangent_window: TimePositive
    tangent_time: TimeNotNegative
    #: period of the logic with the error-controlled integrator [s] (fixed steps: every step)
    sample_time: TimePositive


class Design(Node):
    """Design point of the checks (not used by the kernels)."""

    wheel_radius: Length
    top_speed: Speed


class DriveParameters(DocumentedSet):
    """A checked drive parameter set (SI values in ``.value`` of every numeric leaf)."""

    motor: Motor
    inverter: Inverter
    dcs: Dcs
    escs: Escs
    edcs: Edcs
    design: Design

    @model_validator(mode="after")
    def _consistent(self) -> DriveParameters:
        m = self.motor
        reachable = m.current_limit.value * self.torque_constant
        if m.torque_limit.value > reachable * (1.0 + 1e-12):
            raise bad(
                f"at most motor.current_limit * pole_pairs * magnet_flux = {reachable:.6g} N m "
                "(the torque the current limit allows)",
                m.torque_limit.value, key="motor.torque_limit",
            )
        emf = self.back_emf(self.design.top_speed.value / self.design.wheel_radius.value)
        if emf >= self.voltage_limit:
            raise bad(
                f"small enough that the back-EMF at design.top_speed ({emf:.6g} V) is below the "
                f"voltage limit inverter.dc_link_voltage/sqrt(2) = {self.voltage_limit:.6g} V",
                m.magnet_flux.value, key="motor.magnet_flux",
            )
        largest = 2.0 * self.escs_output_limit
        if self.edcs.torque_threshold.value >= largest:
            raise bad(
                f"below twice the ESCS output limit escs.output_range x motor.torque_limit "
                f"({largest:.6g} N m, the largest difference of an axle's torque requests), or "
                "the shaft never switches off",
                self.edcs.torque_threshold.value, key="edcs.torque_threshold",
            )
        if self.escs.kp.value == 0.0 and self.escs.ki.value == 0.0:
            raise bad("positive when escs.ki is 0 (an electric shaft needs a gain)", 0.0,
                       key="escs.kp")
        self.check_sources()
        return self

    # -- derived quantities ----------------------------------------------------------------
    @property
    def torque_constant(self) -> float:
        """[N m/A] n psi_m: T_m = n psi_m i_q (paper eq. 2)."""
        return self.motor.pole_pairs.value * self.motor.magnet_flux.value

    @property
    def voltage_limit(self) -> float:
        """[V] largest |v_dq| of the ideal inverter: V_dc / sqrt(2).

        Paper eq. 2 has T_m = n psi_m i_q without a 3/2 factor, i.e. the power-invariant Park
        transform (|v_dq| = sqrt(3/2) x phase amplitude); space-vector modulation in its linear
        range gives phase amplitudes up to V_dc / sqrt(3), hence |v_dq| <= V_dc / sqrt(2).
        """
        return self.inverter.dc_link_voltage.value / math.sqrt(2.0)

    @property
    def escs_output_limit(self) -> float:
        """[N m] D, the largest |dT| the electric shaft requests: escs.output_range x the
        torque limit."""
        return self.escs.output_range.value * self.motor.torque_limit.value

    @property
    def rotor_inertia(self) -> float:
        """[kg m^2] of the hub-motor rotor, added to the wheel's spin inertia (paper eq. 2)."""
        return self.motor.rotor_inertia.value

    def back_emf(self, wheel_speed: float) -> float:
        """[V] |v_q| of the back-EMF, n psi_m omega_wheel, at ``wheel_speed`` [rad/s]."""
        return self.torque_constant * wheel_speed

    @property
    def current_loop_time_constant(self) -> float:
        """[s] tau_c of the closed current loop promised by the PI tuning: L_s I_b / (kp V_b).

        With the zero of the PI on the pole of the winding (ki / kp = R_s / L_s, pole-zero
        cancellation) the loop i -> i_ref is exactly 1 / (tau_c s + 1).
        """
        d = self.dcs
        return (self.motor.inductance.value * d.base_current.value
                / (d.kp.value * d.base_voltage.value))

    @property
    def current_loop_cancellation_error(self) -> float:
        """Relative mismatch (ki/kp) / (R_s/L_s) - 1 of the pole-zero cancellation."""
        m = self.motor
        return (self.dcs.ki.value / self.dcs.kp.value) / (
            m.resistance.value / m.inductance.value) - 1.0

    # -- kernel arrays ---------------------------------------------------------------------
    def drive_array(self) -> np.ndarray:
        """PMSM + DCS parameters for :func:`tramdyn.drive.dcs.drive_derivatives`."""
        from tramdyn.drive import dcs

        m, d = self.motor, self.dcs
        out = np.zeros(dcs.N_DRIVE_PARAMS)
        out[dcs.P_RESISTANCE] = m.resistance.value
        out[dcs.P_INDUCTANCE] = m.inductance.value
        out[dcs.P_MAGNET_FLUX] = m.magnet_flux.value
        out[dcs.P_POLE_PAIRS] = m.pole_pairs.value
        out[dcs.P_TORQUE_LIMIT] = m.torque_limit.value
        out[dcs.P_CURRENT_LIMIT] = m.current_limit.value
        out[dcs.P_VOLTAGE_LIMIT] = self.voltage_limit
        out[dcs.P_BASE_CURRENT] = d.base_current.value
        out[dcs.P_BASE_VOLTAGE] = d.base_voltage.value
        out[dcs.P_KP] = d.kp.value
        out[dcs.P_KI] = d.ki.value
        out[dcs.P_TRACKING_RATE] = 1.0 / d.tracking_time.value
        out[dcs.P_DECOUPLING] = 1.0 if d.decoupling.value else 0.0
        return out

    def escs_array(self) -> np.ndarray:
        """ESCS parameters for :func:`tramdyn.drive.escs.escs_references`."""
        from tramdyn.drive import escs

        e = self.escs
        out = np.zeros(escs.N_ESCS_PARAMS)
        out[escs.E_KP] = e.kp.value
        out[escs.E_KI] = e.ki.value
        out[escs.E_KD] = e.kd.value
        out[escs.E_FILTER_TIME] = e.derivative_filter_time.value
        out[escs.E_TRACKING_TIME] = e.tracking_time.value
        out[escs.E_TORQUE_LIMIT] = self.motor.torque_limit.value
        out[escs.E_OUTPUT_LIMIT] = self.escs_output_limit
        return out

    def edcs_array(self, time_step: float) -> np.ndarray:
        """EDCS parameters for :func:`tramdyn.drive.edcs.edcs_update` at the RK4 step [s]."""
        from tramdyn.drive.edcs import edcs_parameter_array

        # the keys of the edcs section are the keywords of edcs_parameter_array, but for
        # sample_time: the period of the EDCS as a sampled controller of the error-controlled
        # stepping (sim/adaptive.py), which the engine reads itself
        values = {key: parameter.value for key, parameter in collect_leaves(self.edcs).items()
                  if key != "sample_time"}
        return edcs_parameter_array(time_step=time_step, **values)

    # -- access (leaves(), values(): DocumentedSet's) -----------------------------------
    def with_values(self, overrides: Mapping[str, Any]) -> DriveParameters:
        """A checked copy with some leaf values replaced (dotted keys, SI values or words).

        For scenario keys such as ``drive.edcs.hold_time``: pass ``{"edcs.hold_time": 0.4}``.
        The source of a replaced value says so. Unknown keys and bad values raise InputError.
        """
        leaves = self.leaves()
        data = self.model_dump(mode="python")
        for key, value in overrides.items():
            if key not in leaves:
                raise InputError(key, value, "a drive parameter key" + did_you_mean(key, leaves))
            node = data
            *parents, last = key.split(".")
            for part in parents:
                node = node[part]
            leaf = dict(node[last])
            leaf["value"] = value
            leaf["source"] = (
                f"assumption: overridden by the user (file value {leaves[key].value})"
            )
            node[last] = leaf
        return drive_from_mapping(data)


# ----------------------------------------------------------------------------------------------
# reading
# ----------------------------------------------------------------------------------------------
def drive_names() -> list[str]:
    """Names of the packaged drive sets (params/drive-*.yaml), the default first."""
    return packaged_names(lambda file: file.startswith(_DRIVE_PREFIX), DEFAULT_DRIVE)


def load_drive(name_or_path: str | os.PathLike[str] = DEFAULT_DRIVE) -> DriveParameters:
    """Read and check a packaged drive set by name, or a YAML file by path."""
    spec = os.fspath(name_or_path)
    names = drive_names()
    if spec in names:
        return _load_packaged(spec)
    path = Path(spec).expanduser()
    if path.suffix.lower() not in YAML_SUFFIXES and not path.is_file():
        raise InputError(
            "drive.parameters", spec,
            f"one of {', '.join(names)} or a path to a YAML file" + did_you_mean(spec, names),
        )
    return drive_from_mapping(yaml_mapping(read_text(path, spec, "drive file"), spec, "drive file"))


@cache
def _load_packaged(name: str) -> DriveParameters:
    return drive_from_mapping(yaml_mapping(packaged_text(name), f"{name} (packaged)", "drive file"))


def drive_from_mapping(data: Mapping[str, Any]) -> DriveParameters:
    """Check a drive parameter tree (as read from YAML)."""
    try:
        return DriveParameters.model_validate(dict(data))
    except ValidationError as exc:
        raise input_error(exc, DriveParameters, "drive") from None


# ----------------------------------------------------------------------------------------------
# documentation
# ----------------------------------------------------------------------------------------------
#: a markdown table of every parameter: key, value, unit, source (for docs/drive.md)
drive_parameter_table = parameter_table


if __name__ == "__main__":  # regenerate the table of docs/drive.md
    print(drive_parameter_table(load_drive()))
