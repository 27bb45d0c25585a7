# Drive of one wheel of the reference tram (Barbera et al., VSD 2014): a gearless wheel-hub
# permanent-magnet synchronous motor (surface magnets, L_d = L_q = L_s) on an ideal inverter,
# its vector control (DCS), the electric shaft of each axle (ESCS) and the switching logic of
# each bogie (EDCS). The paper gives the EDCS numbers but no motor data; the motor is sized
# here from public data of trams with one gearless motor per wheel (Skoda 15T: PMSM; Variobahn:
# asynchronous hub motor), independently of the EDCS thresholds. Arithmetic behind every
# number: docs/drive.md.
# Every leaf: {value, unit (SI, exactly as the loader expects), source}; settings (words,
# flags): {value, source}. A source starts with a key of `sources:` or with "assumption:".

name: drive-hub-motor
description: >-
  Gearless wheel-hub PMSM of a 660 mm tram wheel (46.6 kW, 16 pole pairs, 1400 N m, 600 V DC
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
    motor with permanent magnets"; infobox also: steep gradient 85 permille, axle load 5.2 t,
    capacity 61 seated + 239 standing (Prague); railwaygazette.com/koda-plans-next-praha-tram
    (32935): "designed to cope with steep gradients"
  skoda_electric: >-
    Skoda Electric, "Traction equipment for tramcars", skoda.cz/en/references/traction-equipment-
    for-tramcars: "The direct axle drives with PMSM are cooled by liquid" (the 15T's wheel
    motors drive their wheels without a gearbox)
  variobahn: >-
    City-Bahn Chemnitz, "Variobahn 6NGT-LDZ" (city-bahn.de/ueber-uns/fahrzeuge/variobahn-6ngt-ldz):
    Fahrmotorleistung im Nennpunkt 8 x 45 kW, wheel diameter 663/623 mm new/worn, 80 km/h,
    empty 37.8 t, payload 21.2 t; de.wikipedia "Variobahn": gearless water-cooled wheel-hub
    asynchronous motors ("getriebelos mittels wassergekuehlter Radnaben-Asynchronmotoren");
    ABB Technik 4/1994 26-32 (abstract, fid-move.de): single-wheel drives with gearless hub motors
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
      rating of skoda15t at 40 km/h (1384 N m, 270 A): about 95 % efficiency, usual for a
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
  continuous_power:
    value: 46600.0
    unit: "W"
    source: >-
      skoda15t (16 x 46.6 kW, one permanent-magnet synchronous motor per wheel, gearless:
      skoda_electric); one motor per wheel as here, so the rating maps 1:1 onto each of our
      16 drives. The same class as the gearless hub motors of the Variobahn (variobahn: 45 kW
      per wheel at the nominal point, 663 mm wheels). Not used by the kernels (no power limit is
      modelled, as in the paper): it sets the torque limit below
  torque_limit:
    value: 1400.0
    unit: "N m"
    source: >-
      assumption: no published torque of either motor was found (searched: datasheets and
      papers on the 15T, Variobahn, TSA/Kiepe/Siemens hub motors); the torque of the published
      continuous rating, 46.6 kW (continuous_power) at 40 km/h (33.7 rad/s on r = 0.33 m):
      1384 N m, rounded to 1400 N m. 40 km/h as the end of the constant-torque range is an
      assumption (half the 80 km/h design top speed of skoda15t and variobahn, the usual 2:1
      field-weakening span of tram drives). Plausibility: 16 x 1400 N m / 0.33 m = 67.9 kN,
      1.63 m/s^2 for tram35 at tare (41.6 t), 1.46 m/s^2 at full load (46.5 t), the order of a
      tram's largest service acceleration; it holds a 63 t 15T (42 t + 300 passengers of 70 kg)
      on its 85 permille with 0.22 m/s^2 to spare (skoda15t); the 0.9 m/s^2 braking of the
      paper (772-863 N m per wheel) leaves 540-630 N m per wheel for the electric shaft. Not
      chosen for the EDCS thresholds (the EDCS watches the ESCS request, which the limit does
      not bound: escs.output_range)
  current_limit:
    value: 290.0
    unit: "A"
    source: >-
      assumption: inverter peak current, |i_dq| (power-invariant frame), 6 % above the 273.4 A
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
    source: >-
      assumption: 450 A, the order of the current limit (290 A: 0.64 pu); the PI gains kp, ki
      below are derived with it (tau_c depends on it only through kp V_b / I_b)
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
      Hagglund's rule of thumb for a PI); while a reference saturates the request settles at the
      applied torque plus T_t ki e = kp e (docs/drive.md)
  output_range:
    value: 2.0
    unit: "-"
    source: >-
      assumption: the shaft's output dT (its request) within +-2 x motor.torque_limit, the
      smallest range that reaches every pair of references within +-limit from any driver torque
      within +-limit (beyond it no reference can move); it bounds the request (kp e alone is
      15 kN m at 0.5 rad/s of slip) without pinning it at what the drives apply (docs/drive.md)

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
    value: 0.10
    unit: "rad/s"
    source: >-
      assumption: tuned on tram35 with tune-edcs (issue 18; docs/drive.md, section 9): the
      admissible interval of every bogie over the sensitivity-exit grid (R 25-200 m, 0.5 and
      0.8 m/s^2, tare/full, coasting/traction/braking, with and without irregularity) is
      (0.0481, 0.215) rad/s; 0.10 rad/s is its geometric centre (a factor 2.1 from either
      bound). The paper's 0.05 rad/s (barbera2014 4.3.2 and 5) lies 4 % above the lower bound:
      B3 then switched on 6.4 s after leaving the 25 m curve under traction at full load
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
  criterion:
    value: tolerant
    source: >-
      assumption: (issue 18, docs/drive.md section 9) 'tolerant' is the only criterion that
      keeps the shaft off across the tangent of a reverse curve and on after the last curve
      over the whole envelope (1919 of 1920 bogie runs in the strict reading, against 1888
      'improved' and 'paper' 1920 but with one pair per arc of a reverse curve, 60 of 240
      strict); it costs about 1.5 s more with the shaft off after each curve. 'paper':
      barbera2014 4.3.2 and 5 (on when the 2 s moving average falls below the threshold), the
      criterion of the presets that reproduce the paper (edcs, edcs-braking); 'improved': the
      average over tangent_window below the threshold for tangent_time without a break;
      'tolerant': the same, but an excursion above the threshold shorter than tangent_window
      neither counts nor breaks it (docs/drive.md, section 4)
  tangent_window:
    value: 0.5
    unit: "s"
    source: >-
      assumption: (criteria 'improved' and 'tolerant' only) a quarter of the paper's 2 s, so that the
      average follows the end of a curve within half a second and the delay after the exit is
      set by tangent_time, not by the curve's speed difference (docs/drive.md)
  tangent_time:
    value: 2.7
    unit: "s"
    source: >-
      assumption: (criteria 'improved' and 'tolerant' only) the trailing wheels at one speed for 2.7 s
      before the shaft comes on; delay after the exit 2.8-3.2 s (2.5 s after a transition), inside the issue-18 band:
      on within 3.5 s after the exit, and off through the tangents between reverse curves of
      the envelope (20 m at 7.07 m/s: 2.83 s) (docs/drive.md)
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
