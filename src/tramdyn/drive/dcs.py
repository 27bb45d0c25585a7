"""Drive Control System: vector control of each wheel-hub PMSM, and the drive-state layout.

Per wheel (paper section 4.1): the torque reference, saturated at the torque limit, gives
i_q,ref = T_ref / (n psi_m), saturated at the current limit; i_d,ref = 0 (no field weakening).
Two PI current controllers in per unit (bases I_b, V_b) give the voltages; optionally the
back-EMF and cross-coupling terms are fed forward (``decoupling``), so that with the PI zero
on the winding pole (ki/kp = R_s/L_s) each current follows its reference as
1 / (tau_c s + 1), tau_c = L_s I_b / (kp V_b). The voltage vector is saturated on its magnitude
(|v_dq| <= V_dc/sqrt(2)) with priority to the d axis (v_d clipped to the limit, v_q to what
is left); anti-windup by back-calculation: each integrator is driven also by
(v_sat - v_unsat) / (V_b T_t). With T_t = kp/ki the integral part settles, while saturated, at
the value that holds the present current, so the current leaves the saturation along the
unsaturated first-order response. Inverter and PWM are ideal (paper).

States per wheel, integrated by the caller's RK4 with the mechanics: i_d, i_q [A] and the two
integral parts z_d, z_q [pu voltage] of the PI controllers; per axle the ESCS states
(:mod:`tramdyn.drive.escs`). :class:`DriveLayout` is the one place that defines the layout.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.drive.pmsm import pmsm_current_derivatives, pmsm_torque
from tramdyn.kernel import kernel

# ----------------------------------------------------------------------------------------------
# drive-state layout: [wheel 0: i_d, i_q, z_d, z_q | wheel 1: ... | axle 0: I, x_f | axle 1 ...]
# ----------------------------------------------------------------------------------------------
WHEEL_STATES = 4
I_D = 0  #: d-axis current [A]
I_Q = 1  #: q-axis current [A]
Z_D = 2  #: integral part of the d-axis PI output [pu voltage]
Z_Q = 3  #: integral part of the q-axis PI output [pu voltage]
AXLE_STATES = 2
ESCS_INTEGRAL = 0  #: integral part of the ESCS delta torque [N m]
ESCS_FILTER = 1  #: low-passed speed difference for the derivative [rad/s]


class DriveLayout:
    """Index helpers of the drive-state vector of ``n_wheels`` motors on ``n_axles`` axles.

    Wheel ``w`` occupies ``WHEEL_STATES`` entries from ``wheel(w)``; axle ``a`` occupies
    ``AXLE_STATES`` entries from ``axle(a)`` = 4 n_wheels + 2 a. The kernels compute the same
    offsets inline (``WHEEL_STATES * w + I_Q``, ...).
    """

    def __init__(self, n_wheels: int, n_axles: int):
        if n_wheels < 0 or n_axles < 0:
            raise ValueError("counts must not be negative")
        self.n_wheels = int(n_wheels)
        self.n_axles = int(n_axles)
        self.axle_start = WHEEL_STATES * self.n_wheels
        self.size = self.axle_start + AXLE_STATES * self.n_axles

    def wheel(self, w: int) -> int:
        return WHEEL_STATES * self._check(w, self.n_wheels)

    def current_d(self, w: int) -> int:
        return self.wheel(w) + I_D

    def current_q(self, w: int) -> int:
        return self.wheel(w) + I_Q

    def integrator_d(self, w: int) -> int:
        return self.wheel(w) + Z_D

    def integrator_q(self, w: int) -> int:
        return self.wheel(w) + Z_Q

    def axle(self, a: int) -> int:
        return self.axle_start + AXLE_STATES * self._check(a, self.n_axles)

    def escs_integral(self, a: int) -> int:
        return self.axle(a) + ESCS_INTEGRAL

    def escs_filter(self, a: int) -> int:
        return self.axle(a) + ESCS_FILTER

    @property
    def currents_d(self) -> slice:
        return slice(I_D, self.axle_start, WHEEL_STATES)

    @property
    def currents_q(self) -> slice:
        return slice(I_Q, self.axle_start, WHEEL_STATES)

    def names(self, wheel_labels=None, axle_labels=None) -> list[str]:
        """A label for every entry, e.g. ``i_q[B1A1L]``, ``escs_integral[B1A1]``."""
        wl = list(wheel_labels) if wheel_labels is not None else list(range(self.n_wheels))
        al = list(axle_labels) if axle_labels is not None else list(range(self.n_axles))
        out = []
        for w in wl:
            out += [f"i_d[{w}]", f"i_q[{w}]", f"z_d[{w}]", f"z_q[{w}]"]
        for a in al:
            out += [f"escs_integral[{a}]", f"escs_filter[{a}]"]
        return out

    def zeros(self) -> np.ndarray:
        return np.zeros(self.size)

    @staticmethod
    def _check(i: int, n: int) -> int:
        if not 0 <= i < n:
            raise IndexError(f"index {i} outside 0..{n - 1}")
        return int(i)


# ----------------------------------------------------------------------------------------------
# parameter array (built by DriveParameters.drive_array)
# ----------------------------------------------------------------------------------------------
P_RESISTANCE = 0  #: R_s [ohm]
P_INDUCTANCE = 1  #: L_s [H]
P_MAGNET_FLUX = 2  #: psi_m [Wb]
P_POLE_PAIRS = 3  #: n [-]
P_TORQUE_LIMIT = 4  #: [N m]
P_CURRENT_LIMIT = 5  #: [A]
P_VOLTAGE_LIMIT = 6  #: |v_dq| max [V]
P_BASE_CURRENT = 7  #: I_b [A]
P_BASE_VOLTAGE = 8  #: V_b [V]
P_KP = 9  #: [pu/pu]
P_KI = 10  #: [pu/(pu s)]
P_TRACKING_RATE = 11  #: 1 / T_t of the back-calculation [1/s] (0: no anti-windup)
P_DECOUPLING = 12  #: 1: feed-forward of back-EMF and cross-coupling, 0: plain PI
N_DRIVE_PARAMS = 13


@kernel(entry=True)
def current_reference(torque_reference, params):
    """i_q,ref [A]: the torque reference saturated at the torque limit, over n psi_m,
    saturated at the current limit (i_d,ref is 0)."""
    limit = params[P_TORQUE_LIMIT]
    torque = min(max(torque_reference, -limit), limit)
    i_q = torque / (params[P_POLE_PAIRS] * params[P_MAGNET_FLUX])
    i_max = params[P_CURRENT_LIMIT]
    return min(max(i_q, -i_max), i_max)


@kernel
def dcs_voltages(i_d, i_q, z_d, z_q, i_d_ref, i_q_ref, electrical_speed, params):
    """Current controllers of one motor.

    Returns (v_d, v_q) [V] applied to the motor after the magnitude saturation, and
    (dz_d/dt, dz_q/dt) [pu/s] of the integral parts including the anti-windup term.
    """
    base_current = params[P_BASE_CURRENT]
    base_voltage = params[P_BASE_VOLTAGE]
    kp = params[P_KP]
    ki = params[P_KI]
    error_d = (i_d_ref - i_d) / base_current
    error_q = (i_q_ref - i_q) / base_current
    u_d = kp * error_d + z_d
    u_q = kp * error_q + z_q
    if params[P_DECOUPLING] != 0.0:
        inductance = params[P_INDUCTANCE]
        u_d -= electrical_speed * inductance * i_q / base_voltage
        u_q += electrical_speed * (params[P_MAGNET_FLUX] + inductance * i_d) / base_voltage
    # |v| <= limit with priority to the d axis: v_d keeps i_d = 0, v_q gets what is left
    # (a uniform scaling of the vector lets i_d drift positive and loses torque; docs/drive.md)
    limit = params[P_VOLTAGE_LIMIT] / base_voltage
    s_d = min(max(u_d, -limit), limit)
    room = math.sqrt(max(limit * limit - s_d * s_d, 0.0))
    s_q = min(max(u_q, -room), room)
    tracking = params[P_TRACKING_RATE]
    dz_d = ki * error_d + tracking * (s_d - u_d)
    dz_q = ki * error_q + tracking * (s_q - u_q)
    return s_d * base_voltage, s_q * base_voltage, dz_d, dz_q


@kernel
def _wheel_voltages(drive_state, o, wheel_speed, torque_reference, params):
    """(v_d, v_q, dz_d/dt, dz_q/dt) of the motor whose states start at ``o``: its controllers
    on the references of ``torque_reference`` [N m] (i_d,ref = 0). The one place the
    integrator's voltages are formed, so that the recorded voltages and powers are those
    that drive the currents."""
    return dcs_voltages(
        drive_state[o + I_D], drive_state[o + I_Q], drive_state[o + Z_D], drive_state[o + Z_Q],
        0.0, current_reference(torque_reference, params), params[P_POLE_PAIRS] * wheel_speed,
        params,
    )


@kernel
def drive_derivatives(
    t, wheel_speed, torque_reference, drive_state, d_drive_state, torque_motor_out, params
):
    """Derivatives of the motor states of every wheel, and the electromagnetic torques.

    t [s] (unused: the drive is time-invariant), wheel_speed[nw] [rad/s], torque_reference[nw]
    [N m] (the ESCS output, saturated again here), drive_state / d_drive_state: the drive-state
    vector of :class:`DriveLayout` (only the 4 nw wheel entries are read and written),
    torque_motor_out[nw] [N m] = n psi_m i_q, params: :meth:`DriveParameters.drive_array`.
    """
    n_wheels = wheel_speed.size
    pole_pairs = params[P_POLE_PAIRS]
    resistance = params[P_RESISTANCE]
    inductance = params[P_INDUCTANCE]
    magnet_flux = params[P_MAGNET_FLUX]
    for w in range(n_wheels):
        o = WHEEL_STATES * w
        i_d = drive_state[o + I_D]
        i_q = drive_state[o + I_Q]
        v_d, v_q, dz_d, dz_q = _wheel_voltages(
            drive_state, o, wheel_speed[w], torque_reference[w], params
        )
        di_d, di_q = pmsm_current_derivatives(
            v_d, v_q, i_d, i_q, pole_pairs * wheel_speed[w], resistance, inductance, magnet_flux
        )
        d_drive_state[o + I_D] = di_d
        d_drive_state[o + I_Q] = di_q
        d_drive_state[o + Z_D] = dz_d
        d_drive_state[o + Z_Q] = dz_q
        torque_motor_out[w] = pmsm_torque(i_q, pole_pairs, magnet_flux)


@kernel
def drive_voltages(wheel_speed, torque_reference, drive_state, voltage_out, params):
    """Applied (v_d, v_q) [V] of every motor into voltage_out[nw, 2] (for recording)."""
    for w in range(wheel_speed.size):
        v_d, v_q, _, _ = _wheel_voltages(
            drive_state, WHEEL_STATES * w, wheel_speed[w], torque_reference[w], params
        )
        voltage_out[w, 0] = v_d
        voltage_out[w, 1] = v_q


@kernel
def drive_power(w, wheel_speed, torque_reference, drive_state, params):
    """(electrical power v_d i_d + v_q i_q, copper losses R_s (i_d^2 + i_q^2)) [W] of motor w
    at its terminals, with the voltages its controllers apply (``wheel_speed``,
    ``torque_reference`` [N m] of that wheel).

    The power-invariant frame makes v.i the power the inverter delivers (no 3/2): it equals
    the shaft power n psi_m i_q w plus the copper losses plus d/dt (L_s |i|^2 / 2) (pmsm.py).
    Negative when the motor regenerates."""
    o = WHEEL_STATES * w
    v_d, v_q, _, _ = _wheel_voltages(drive_state, o, wheel_speed, torque_reference, params)
    i_d = drive_state[o + I_D]
    i_q = drive_state[o + I_Q]
    return v_d * i_d + v_q * i_q, params[P_RESISTANCE] * (i_d * i_d + i_q * i_q)


def magnetic_energy(i_d, i_q, params: np.ndarray):
    """Energy stored in the windings' inductance, L_s (i_d^2 + i_q^2) / 2 [J] (the part of the
    electrical power v.i that is neither shaft power nor copper loss; arrays or floats)."""
    return 0.5 * params[P_INDUCTANCE] * (np.square(i_d) + np.square(i_q))


def steady_drive_state(
    drive_state: np.ndarray, wheel_speed: np.ndarray, torque_reference: np.ndarray,
    params: np.ndarray,
) -> None:
    """Fill the wheel entries of ``drive_state`` with the unsaturated steady state.

    i_d = 0, i_q = i_q,ref and the PI integral parts that hold it at constant speed (with
    decoupling: z_d = 0, z_q = R_s i_q / V_b; without: the full voltage in pu). A start from
    this state avoids a current transient at t = 0. Voltage saturation is not checked.
    """
    for w in range(wheel_speed.size):
        o = WHEEL_STATES * w
        i_q = float(current_reference(float(torque_reference[w]), params))
        we = params[P_POLE_PAIRS] * float(wheel_speed[w])
        v_d = -we * params[P_INDUCTANCE] * i_q
        v_q = params[P_RESISTANCE] * i_q + we * params[P_MAGNET_FLUX]
        if params[P_DECOUPLING] != 0.0:
            v_d = 0.0
            v_q = params[P_RESISTANCE] * i_q
        drive_state[o + I_D] = 0.0
        drive_state[o + I_Q] = i_q
        drive_state[o + Z_D] = v_d / params[P_BASE_VOLTAGE]
        drive_state[o + Z_Q] = v_q / params[P_BASE_VOLTAGE]
