"""Electric Shaft Control System: a PID on the speed difference of an axle's two wheels.

Per axle (paper section 4.2), with e = w_left - w_right [rad/s]:

    u  = kp e + I + kd de_f/dt          (de_f/dt = (e - x_f) / tau_f, dx_f/dt = (e - x_f)/tau_f)
    dT = clip(u, +-D)                    (D = output_range x torque limit: the shaft's request)
    T_req,left  = T_driver - a dT,   T_req,right = T_driver + a dT      (what the ESCS asks for)
    T_ref,left  = sat(T_driver - a dT)
    T_ref,right = sat(T_driver + a dT)  (sat: +-torque limit of the drive, T_driver clipped first)

so a faster left wheel (e > 0) is braked and the right one driven, and without saturation the
mean of the two references is the driver's torque. ``a`` in [0, 1] is the shaft authority from
the EDCS (1: electric shaft on, 0: independent wheels with the driver torque only). In shaft
terms ki is a torsional stiffness [N m/rad] (I = ki x relative twist), kp a torsional damper
[N m s/rad] and kd an inertia coupling [N m s^2/rad].

The requests T_req are the signal the EDCS watches (paper 4.3.1: "the difference between the
reference torques required by the ESCS on the trailing axle"): |T_req,R - T_req,L| = 2 a |dT|,
before the drive's limit. Two choices keep that request meaningful while the motors saturate:

* anti-windup by back-calculation against what is applied,

      dI/dt = ki e + (dT_applied - u) / T_t,   dT_applied = (T_ref,right - T_ref,left) / 2,

  which is zero while the shaft is fully on and unsaturated. While a reference saturates, I
  settles within T_t where u = dT_applied + T_t ki e, i.e. (T_t = kp/ki) the applied half
  difference plus kp e: the request then says what the drives deliver plus the proportional
  torque for the speed difference they could not hold, and it grows with that difference
  instead of being pinned at the limit (a saturated reference carries no information about how
  far the axle is from what the shaft wants) or winding up without bound (without anti-
  windup I grows as ki x twist, 1.35 MN m/s at 0.45 rad/s). Conditional integration (freezing
  I while saturated) was not chosen: its request keeps the integral of the moment the limit
  was reached, however the speed difference develops afterwards. The same term keeps I from
  integrating the curve's speed difference while the authority is below 1 (at a = 0 it
  settles within T_t at u = T_t ki e, i.e. kp e: a switch-on starts from the proportional part
  alone);
* the output range D = ``output_range`` x the drive's torque limit (2: the smallest range in
  which every pair of references within +-limit can be reached from any driver torque within
  +-limit; beyond it no reference can move). It bounds the request (the proportional part at a
  large slip would otherwise ask tens of kN m) without pinning it below what the drives can
  apply.
"""

from __future__ import annotations

import numpy as np

from tramdyn.drive.dcs import (
    AXLE_STATES,
    ESCS_FILTER,
    ESCS_INTEGRAL,
    WHEEL_STATES,
    drive_derivatives,
)
from tramdyn.kernel import kernel

E_KP = 0  #: [N m s/rad]
E_KI = 1  #: [N m/rad]
E_KD = 2  #: [N m s^2/rad]
E_FILTER_TIME = 3  #: tau_f [s]
E_TRACKING_TIME = 4  #: T_t [s]
E_TORQUE_LIMIT = 5  #: saturation of each reference [N m]
E_OUTPUT_LIMIT = 6  #: D, largest |dT| the shaft requests [N m]
N_ESCS_PARAMS = 7


@kernel
def escs_axle(speed_left, speed_right, driver_torque, authority, integral, filtered, params):
    """One axle: (T_ref,left, T_ref,right, dI/dt, dx_f/dt, dT, T_req,left, T_req,right).

    speeds [rad/s], driver_torque [N m] per wheel, authority [-], integral I [N m], filtered
    x_f [rad/s]; dT [N m] is the shaft's output (within +-D) before the authority and the
    saturation; T_req the requests before the drive's limit, T_ref the references after it.
    """
    error = speed_left - speed_right
    derivative = (error - filtered) / params[E_FILTER_TIME]
    unclipped = params[E_KP] * error + integral + params[E_KD] * derivative
    output = params[E_OUTPUT_LIMIT]
    delta = min(max(unclipped, -output), output)
    limit = params[E_TORQUE_LIMIT]
    driver = min(max(driver_torque, -limit), limit)
    left = min(max(driver - authority * delta, -limit), limit)
    right = min(max(driver + authority * delta, -limit), limit)
    applied = 0.5 * (right - left)
    d_integral = params[E_KI] * error + (applied - unclipped) / params[E_TRACKING_TIME]
    request_left = driver_torque - authority * delta
    request_right = driver_torque + authority * delta
    return left, right, d_integral, derivative, delta, request_left, request_right


@kernel
def escs_references(
    t, wheel_speed, driver_torque, authority, axle_wheels, drive_state, d_drive_state,
    torque_reference_out, torque_request_out, escs_params,
):
    """Reference torques of every wheel of the axles in ``axle_wheels`` and the ESCS state
    derivatives.

    t [s] (unused), wheel_speed[nw] [rad/s], driver_torque [N m] per wheel (one value for the
    vehicle), authority[na] [-] per axle, axle_wheels[na, 2] (int: left and right wheel index),
    drive_state / d_drive_state: the :class:`~tramdyn.drive.dcs.DriveLayout` vector (only the
    2 na axle entries are written), torque_reference_out[nw] [N m] (after the drive's limit),
    torque_request_out[nw] [N m] (the requests before it), escs_params:
    :meth:`DriveParameters.escs_array`.
    """
    base = WHEEL_STATES * wheel_speed.size
    for a in range(axle_wheels.shape[0]):
        left_wheel = axle_wheels[a, 0]
        right_wheel = axle_wheels[a, 1]
        o = base + AXLE_STATES * a
        left, right, d_integral, d_filtered, _, request_left, request_right = escs_axle(
            wheel_speed[left_wheel], wheel_speed[right_wheel], driver_torque, authority[a],
            drive_state[o + ESCS_INTEGRAL], drive_state[o + ESCS_FILTER], escs_params,
        )
        torque_reference_out[left_wheel] = left
        torque_reference_out[right_wheel] = right
        torque_request_out[left_wheel] = request_left
        torque_request_out[right_wheel] = request_right
        d_drive_state[o + ESCS_INTEGRAL] = d_integral
        d_drive_state[o + ESCS_FILTER] = d_filtered


@kernel
def drive_system_derivatives(
    t, wheel_speed, driver_torque, authority, axle_wheels, drive_state, d_drive_state,
    torque_reference_out, torque_request_out, torque_motor_out, drive_params, escs_params,
):
    """ESCS then DCS + PMSM of every wheel: all drive-state derivatives, the references and
    the electromagnetic torques (:func:`escs_references` + :func:`drive_derivatives`)."""
    escs_references(
        t, wheel_speed, driver_torque, authority, axle_wheels, drive_state, d_drive_state,
        torque_reference_out, torque_request_out, escs_params,
    )
    drive_derivatives(
        t, wheel_speed, torque_reference_out, drive_state, d_drive_state, torque_motor_out,
        drive_params,
    )


def initialise_escs_state(
    drive_state: np.ndarray, wheel_speed: np.ndarray, axle_wheels: np.ndarray
) -> None:
    """Integral parts to 0 and derivative filters to the present speed differences (no
    derivative kick at t = 0)."""
    base = WHEEL_STATES * wheel_speed.size
    for a in range(axle_wheels.shape[0]):
        o = base + AXLE_STATES * a
        drive_state[o + ESCS_INTEGRAL] = 0.0
        drive_state[o + ESCS_FILTER] = (
            wheel_speed[axle_wheels[a, 0]] - wheel_speed[axle_wheels[a, 1]]
        )
