# The electronic differential of every bogie over the operating envelope (issue 18, item 3).
# tram35 (the edcs preset: ERRI B176 high, 50 m curves without transition after a 7 m
# approach, constant speed), drive.mode edcs. Targets, per bogie and curve, judged by the
# metric edcs_timing (src/tramdyn/sweep/metrics.py): off within 1.5 s after its trailing axle
# enters a sharp curve (R <= 100 m), on within 3.5 s after it leaves; R >= 200 m: no switching
# or one clean off/on pair; never on tangent track. The pass table per case and bogie:
#   tramdyn sweep docs/studies/edcs-envelope.yaml --out out-envelope
#   python -m tramdyn.sweep.envelope out-envelope
#
# Grid: radius 25, 50, 100, 200, 300 m x lateral acceleration 0.5 and 0.8 m/s^2 (speed
# sqrt(a R)) x load and driver torque (tare/full x coasting, traction 0.8 m/s^2, braking
# 0.9 m/s^2) x criterion (paper, improved) x seeds 1-5 = 600 runs; plus the cases below
# (12 with transitions, both switching modes; 12 reverse curves; 12 tangents), listed for both
# criteria (the extra cases are not crossed with the grid), each with the 5 seeds:
# 36 x 2 x 5 = 360 runs. 960 runs in all.
#
# Driver torque per wheel: mass x a x wheel radius / 16 motored wheels (docs/sweep.md):
# traction 0.8 m/s^2: tare 41 600 kg x 0.8 x 0.33 / 16 = 686.4 N m, full 46 498.5 kg: 767.2 N m;
# braking 0.9 m/s^2: 772.2 / 863.1 N m. As in the sensitivity presets the runs are at
# constant speed (the speed control absorbs the torque): the torque acts while every bogie
# enters and leaves its curve, and the lateral acceleration stays that of the case.
#
# Durations: the last bogie's trailing axle (32.3 m behind the first axle) leaves the curve
# after (7 + 50 + 32.3) m / speed; 3.5 s (the 'on' allowance) and 1.5 s more follow.
name: edcs-envelope
description: "EDCS of every bogie of tram35 over radius, speed, load, driver torque, criterion (issue 18)"
base: edcs
set: {drive.mode: edcs}
linked:
  operating_point:                  # radius, speed sqrt(a R), duration
    - {track.curve.radius: 25, speed: 3.536, duration: 30.5}   # 0.5 m/s^2
    - {track.curve.radius: 25, speed: 4.472, duration: 25.0}   # 0.8 m/s^2
    - {track.curve.radius: 50, speed: 5.0, duration: 23.0}
    - {track.curve.radius: 50, speed: 6.325, duration: 19.2}
    - {track.curve.radius: 100, speed: 7.071, duration: 17.7}
    - {track.curve.radius: 100, speed: 8.944, duration: 15.0}
    - {track.curve.radius: 200, speed: 10.0, duration: 14.0}
    - {track.curve.radius: 200, speed: 12.649, duration: 12.1}
    - {track.curve.radius: 300, speed: 12.247, duration: 12.3}
    - {track.curve.radius: 300, speed: 15.492, duration: 10.8}
  load_and_driver_torque:
    - {vehicle.load: tare, drive.driver_torque: coasting}
    - {vehicle.load: tare, drive.driver_torque: 686.4}     # traction 0.8 m/s^2
    - {vehicle.load: tare, drive.driver_torque: -772.2}    # braking 0.9 m/s^2
    - {vehicle.load: full, drive.driver_torque: coasting}
    - {vehicle.load: full, drive.driver_torque: 767.2}
    - {vehicle.load: full, drive.driver_torque: -863.1}
grid:
  drive.edcs.criterion: [paper, improved]
cases:
  # ---- criterion paper ----
  # curves with transitions (10 m clothoids at both ends of the 50 m arc: 70 m of curved
  # track), 0.5 m/s^2, coasting, both switching modes (smooth: the authority ramps at
  # edcs.ramp_rate)
  - {drive.edcs.criterion: paper, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: paper, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: paper, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: paper, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: paper, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: paper, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: paper, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  # reverse curves (docs/routes.md): 7 m, 30 m left, 10 or 20 m of tangent, 30 m right,
  # then 32.3 m + 6 s of running for the last bogie's 'on'; the run ends at the route's
  # end. 0.5 m/s^2; coasting at tare and full load, braking at tare
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  # tangent track, ERRI B176 high: never off (the slowest and the fastest speed of the grid)
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: 686.4}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: -772.2}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: 767.2}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: -863.1}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: 686.4}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: -772.2}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: 767.2}
  - {drive.edcs.criterion: paper, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: -863.1}
  # ---- criterion improved ----
  # curves with transitions (10 m clothoids at both ends of the 50 m arc: 70 m of curved
  # track), 0.5 m/s^2, coasting, both switching modes (smooth: the authority ramps at
  # edcs.ramp_rate)
  - {drive.edcs.criterion: improved, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: improved, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 50, track.curve.transition: 10.0,
     speed: 5.0, duration: 27.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: improved, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: improved, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 100, track.curve.transition: 10.0,
     speed: 7.071, duration: 20.5, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: improved, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: tare, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  - {drive.edcs.criterion: improved, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: step}
  - {drive.edcs.criterion: improved, track.curve.radius: 200, track.curve.transition: 10.0,
     speed: 10.0, duration: 16.0, vehicle.load: full, drive.driver_torque: coasting, drive.edcs.switching: smooth}
  # reverse curves (docs/routes.md): 7 m, 30 m left, 10 or 20 m of tangent, 30 m right,
  # then 32.3 m + 6 s of running for the last bogie's 'on'; the run ends at the route's
  # end. 0.5 m/s^2; coasting at tare and full load, braking at tare
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  # tangent track, ERRI B176 high: never off (the slowest and the fastest speed of the grid)
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: 686.4}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: tare,
     drive.driver_torque: -772.2}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: 767.2}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
     drive.driver_torque: -863.1}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: 686.4}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: tare,
     drive.driver_torque: -772.2}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: coasting}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: 767.2}
  - {drive.edcs.criterion: improved, track.curve: null, speed: 15.492, duration: 10.0, vehicle.load: full,
     drive.driver_torque: -863.1}
seeds: [1, 2, 3, 4, 5]
metrics: [edcs_timing, frictional_energy, lateral_force_peak, max_derailment_quotient,
          torque_difference_sustained, trailing_torque_difference_max]
