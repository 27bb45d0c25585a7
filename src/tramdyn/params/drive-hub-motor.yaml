# Drive of one wheel of the reference tram (Barbera et al., VSD 2014): a gearless wheel-hub
# permanent-magnet synchronous motor (surface magnets, L_d = L_q = L_s) on an ideal inverter,
# its vector control (DCS), the electric shaft of each axle (ESCS) and the switching logic of
# each bogie (EDCS). The paper gives the EDCS numbers but no motor data; the motor is sized
# here from public data of a tram with one PMSM per wheel (Skoda 15T) and from the requirements
# of the paper's thresholds. Arithmetic behind every number: docs/drive.md.
# Every leaf: {value, unit (SI, exactly as the loader expects), source}; settings (words,
# flags): {value, source}. A source starts with a key of `sources:` or with "assumption:".

name: drive-hub-motor
description: >-
  Gearless wheel-hub PMSM of a 660 mm tram wheel (16 pole pairs, 2200 N m peak, 600 V DC
  supply), per-unit PI current control with pole-zero cancellation (1 ms current loop),
  electric-shaft PID about as stiff as a steel axle, and the paper's EDCS thresholds.

sources:
  barbera2014: >-
    Barbera, Bucca, Corradi, Facchinetti, Mapelli, "Electronic differential for tramcar bogies:
    system development and performance evaluation by means of numerical simulation",
    Vehicle System Dynamics 52(9) 2014; eq. 2 (PMSM), section 4.1 (DCS: i_d = 0, PI in per
    unit, saturated reference and output), 4.2 (ESCS), 4.3 and 5 (EDCS: 4000 N m for more
    than 0.5 s, off within 0.1 s, moving average over 2 s against 0.05 rad/s)
  skoda15t: >-
    "Skoda 15 T", en.wikipedia.org, infobox: Prague 15T ForCity, 42 t, 16 of 16 wheels driven,
    16 x 46.6 kW permanent-magnet synchronous motors, design top speed 80 km/h;
    opravnatramvaji.cz/en/references/trams/15t: "Each wheel is driven by its own synchronous
    motor with permanent magnets"
  atm7100: >-
    "Tram ATM serie 7100", it.wikipedia.org, infobox: wheel diameter 660 mm, top speed 70 km/h
    (as in the vehicle set tram35)
  tram35: >-
    tramdyn vehicle set tram35 (src/tramdyn/params/tram35.yaml): bodies.wheel.mass includes a
    hub-motor rotor of 80 kg at about 0.25 m (5 kg m^2), bodies.wheel.spin_inertia
    (10 kg m^2) excludes it; curve run of
    module-a (tare, solid axles, 100 m radius, 25 km/h): trailing-axle longitudinal creep
    forces 7.5 kN per wheel, i.e. 2.48 kN m about the axle at r = 0.33 m
  en50163: >-
    EN 50163 "Railway applications - Supply voltages of traction systems": nominal 600 V and
    750 V DC for tramways; 600 V DC is the Milan tram network's supply

motor:
  resistance:
    value: 0.03
    unit: "ohm"
    source: >-
      assumption: copper losses R i_q^2 = 2.2 kW at the current of the 46.6 kW continuous
      rating of skoda15t at 40 km/h (1380 N m, 270 A): about 95 % efficiency, usual for a
      direct-drive PMSM of this size; 0.032 pu of the base impedance 0.943 ohm
  inductance:
    value: 5.0e-4
    unit: "H"
    source: >-
      assumption: synchronous reactance 0.50 pu (942.7 rad/s electrical at 70 km/h, base
      impedance 0.943 ohm), within the 0.3-0.6 pu usual for surface-magnet machines; at full
      torque and 70 km/h |v_dq| = 374 V fits the 424 V limit with i_d = 0; L_s/R_s = 16.7 ms
  magnet_flux:
    value: 0.32
    unit: "Wb"
    source: >-
      assumption: back-EMF n psi_m omega = 301.7 V at 70 km/h (58.92 rad/s, r = 0.33 m), 0.71 of
      the voltage limit 424.3 V, leaving room for R_s i_q and omega L_s i_q with i_d = 0
  pole_pairs:
    value: 16
    unit: "-"
    source: >-
      assumption: low-speed direct drive; 150 Hz electrical at 70 km/h, a pole pitch of about
      45 mm on an air-gap diameter of about 0.45 m inside a 660 mm wheel (atm7100)
  rotor_inertia:
    value: 5.0
    unit: "kg m^2"
    source: >-
      tram35 (rotor 80 kg at about 0.25 m, its mass in tram35's bodies.wheel.mass); added to
      every wheel's spin inertia (tram35's bodies.wheel.spin_inertia, 10 kg m^2, is the wheel
      without it), in every drive mode
  torque_limit:
    value: 2050.0
    unit: "N m"
    source: >-
      assumption: peak torque per wheel chosen for the paper's thresholds: above 2000 N m, so
      that the saturated references of an axle differ by 4100 N m > 4000 N m (barbera2014
      4.3.1), and below what the trailing wheels of the lightest (end) bogie of tram35 at tare
      can transmit, mu Q r = 0.3 x 21.9 kN x 0.33 m = 2.17 kN m, so that the ESCS saturates in
      the 100 m curve as in the paper's figs. 8 and 10 (with 2200 N m the tare end bogie slips
      first and the switch-off comes 3 s late: edcs preset, B1 off at 4.6 s instead of 1.3 s);
      1.5 times the 1380 N m of the continuous rating (skoda15t) at 40 km/h; 16 wheels give
      99 kN on the 46.5 t tram (2.1 m/s^2, below adhesion at mu = 0.3)
  current_limit:
    value: 420.0
    unit: "A"
    source: >-
      assumption: inverter peak current, |i_dq| (power-invariant frame), 5 % above the 400.4 A
      of the torque limit (n psi_m = 5.12 N m/A)

inverter:
  dc_link_voltage:
    value: 600.0
    unit: "V"
    source: >-
      en50163 (600 V DC nominal, the supply of Milan's trams); ideal inverter and PWM
      (barbera2014 4.1), linear space-vector range: |v_dq| <= V_dc/sqrt(2) = 424.3 V

dcs:
  base_current:
    value: 450.0
    unit: "A"
    source: "assumption: the current limit, so that 1 pu is the largest current"
  base_voltage:
    value: 424.264
    unit: "V"
    source: "assumption: the voltage limit V_dc/sqrt(2), so that 1 pu is the largest voltage"
  kp:
    value: 0.530330
    unit: "-"
    source: >-
      assumption: closed current loop 1 / (tau_c s + 1) with tau_c = 1 ms (160 Hz, usual for a
      traction inverter switching at a few kHz; 10-90 % rise time 2.2 ms), kp = L_s I_b /
      (tau_c V_b) = 5e-4 x 450 / (1e-3 x 424.264)
  ki:
    value: 31.8198
    unit: "1/s"
    source: >-
      assumption: PI zero on the winding pole (pole-zero cancellation, ki/kp = R_s/L_s =
      60 1/s): ki = R_s I_b / (tau_c V_b) = 0.03 x 450 / (1e-3 x 424.264)
  tracking_time:
    value: 0.0166667
    unit: "s"
    source: >-
      assumption: back-calculation time equal to the integral time kp/ki = L_s/R_s = 16.7 ms:
      while saturated the integral part then settles at the value that holds the present
      current, and the current leaves the saturation along the 1 ms first-order response
      (docs/drive.md: recovery 4.3 ms, against 59-72 ms with tracking times of 2-33 ms and no settling
      within 100 ms without anti-windup)
  decoupling:
    value: true
    source: >-
      assumption: feed-forward of the back-EMF and of the cross-coupling terms, the usual
      complement of the PI pair that makes vector control "a sort of equivalent DC motor
      control" (barbera2014 4.1); with it the loop is exactly first order

escs:
  kp:
    value: 3.0e+4
    unit: "N m s/rad"
    source: >-
      assumption: about the wheel-rail creep damping f11 r^2 / V of one wheel at 40 km/h
      (5e6 N x 0.109 m^2 / 11.1 m/s = 4.9e4 N m s/rad); crossover of the differential loop
      0.75-2.1 krad/s (rail damping 4.9e4 ... 0), phase margin 33 deg with saturated creep (no
      rail damping), 52-130 deg with 1e4-4.9e4 N m s/rad of it (docs/drive.md)
  ki:
    value: 3.0e+6
    unit: "N m/rad"
    source: >-
      assumption: a virtual torsional stiffness of the order of a steel axle's (d = 160 mm,
      1.5 m: G J / l = 3.4e6 N m/rad); PI zero at 100 rad/s, a decade below the crossover;
      self-centring moment of the electric axle within 5 % of a rigid one at 1 Hz, 10 % at
      2 Hz (docs/drive.md)
  kd:
    value: 6.0
    unit: "N m s^2/rad"
    source: >-
      assumption: small inertia coupling that adds about 8 deg of phase margin in the worst
      case (saturated creep); larger values amplify the noise of the measured speeds
  derivative_filter_time:
    value: 5.0e-4
    unit: "s"
    source: >-
      assumption: first-order filter of the derivative, 0.5 ms, not below the engine's step
      (1/3 ms rk4, 0.5 ms ros2)
  tracking_time:
    value: 0.01
    unit: "s"
    source: >-
      assumption: back-calculation time equal to the integral time kp/ki = 10 ms (Astrom and
      Hagglund's rule of thumb for a PI)

edcs:
  torque_threshold:
    value: 4000.0
    unit: "N m"
    source: "barbera2014 4.3.1 and 5"
  hold_time:
    value: 0.5
    unit: "s"
    source: "barbera2014 4.3.1 and 5 (above the threshold for more than 0.5 s)"
  switch_off_time:
    value: 0.1
    unit: "s"
    source: "barbera2014 5 (the electric shaft is deactivated in 0.1 s); a linear ramp"
  switch_on_time:
    value: 0.1
    unit: "s"
    source: >-
      assumption: the paper calls the switching instantaneous on curves without transition
      (barbera2014 4) and gives no time for the activation; the same 0.1 s ramp as the
      deactivation avoids a torque step (0 s is allowed: at once)
  average_window:
    value: 2.0
    unit: "s"
    source: "barbera2014 5 (moving average over a time interval of 2 s)"
  speed_threshold:
    value: 0.05
    unit: "rad/s"
    source: "barbera2014 4.3.2 and 5"
  switching:
    value: step
    source: >-
      barbera2014 4 (curves without transition: switching as fast as the switch-off time);
      'smooth' ramps the authority at ramp_rate for curves with transitions (the paper's
      future work)
  ramp_rate:
    value: 1.0
    unit: "1/s"
    source: >-
      assumption: smooth mode, authority 1 -> 0 in 1 s, i.e. over 10 m at 36 km/h, the order of
      a short tramway transition curve
  average:
    value: signed
    source: >-
      assumption: the moving average of the signed difference w_L - w_R, compared in
      magnitude with the threshold; random oscillations from track irregularity average out
      (barbera2014 4.3.2), the kinematic difference of a curve (0.45 rad/s at 36 km/h on 100 m)
      does not; 'absolute' averages |w_L - w_R| instead
  sample_time:
    value: 0.0005
    unit: "s"
    source: >-
      assumption: the paper gives no sample period of the logic; 0.5 ms (2 kHz) is the fixed
      step at which the engine ran it before the error-controlled integrator (issue 19), so the
      switching instants keep that resolution. Used with adaptive steps only: the fixed-step
      methods run the logic at every step, as before

design:
  wheel_radius:
    value: 0.33
    unit: "m"
    source: "atm7100 (wheel diameter 660 mm)"
  top_speed:
    value: 19.4444
    unit: "m/s"
    source: "atm7100 (70 km/h)"
