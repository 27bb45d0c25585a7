"""Permanent-magnet synchronous wheel-hub motor in its rotor (d, q) frame (paper eq. 2).

    v_d = R_s i_d - w_e L_s i_q + L_s di_d/dt
    v_q = R_s i_q + w_e psi_m + w_e L_s i_d + L_s di_q/dt
    T_m = n psi_m i_q,          w_e = n w_wheel

with R_s, L_s (L_d = L_q: surface magnets), psi_m the magnet flux, n the pole pairs and w_e the
electrical speed. T_m = n psi_m i_q without a 3/2 factor means the power-invariant Park
transform: the electrical power v_d i_d + v_q i_q equals the mechanical T_m w_wheel plus the
copper losses R_s (i_d^2 + i_q^2) plus the change of the magnetic energy. The rotor is rigidly
part of the wheel (gearless hub motor): its inertia adds to the wheel's spin inertia and
T_m acts on the wheel, the reaction on the bogie frame. SI units throughout.
"""

from __future__ import annotations

from tramdyn.kernel import kernel


@kernel
def pmsm_current_derivatives(
    v_d, v_q, i_d, i_q, electrical_speed, resistance, inductance, magnet_flux
):
    """(di_d/dt, di_q/dt) [A/s] from the voltages [V], currents [A] and w_e [rad/s]."""
    di_d = (v_d - resistance * i_d + electrical_speed * inductance * i_q) / inductance
    di_q = (
        v_q - resistance * i_q - electrical_speed * (magnet_flux + inductance * i_d)
    ) / inductance
    return di_d, di_q


@kernel
def pmsm_torque(i_q, pole_pairs, magnet_flux):
    """Electromagnetic torque [N m] on the wheel: n psi_m i_q."""
    return pole_pairs * magnet_flux * i_q
