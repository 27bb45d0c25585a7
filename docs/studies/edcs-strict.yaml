# Issue 18: the 'tolerant' switch-on criterion on the cases where 'improved' failed in
# docs/studies/edcs-envelope.yaml (R 200/300 m at 12-15.5 m/s: on 5-6 s after the exit), on
# its reverse curves (strict reading: off across the tangent between the arcs) and on a few
# sharp curves (on within 3.5 s after the exit). Same base, metric and seeds as the envelope.
#   tramdyn sweep docs/studies/edcs-strict.yaml --out out-strict --workers 1
name: edcs-strict
description: "EDCS criterion 'tolerant' on improved's failing, reverse-curve and sharp cases (issue 18)"
base: edcs
set: {drive.mode: edcs}
cases:
  # improved's failures in the envelope (12 combinations of operating point, load, torque)
  - {drive.edcs.criterion: tolerant, track.curve.radius: 200, speed: 12.649, duration: 12.1, vehicle.load: tare, drive.driver_torque: coasting}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 200, speed: 12.649, duration: 12.1, vehicle.load: tare, drive.driver_torque: -772.2}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 200, speed: 12.649, duration: 12.1, vehicle.load: full, drive.driver_torque: -863.1}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 12.247, duration: 12.3, vehicle.load: tare, drive.driver_torque: -772.2}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 12.247, duration: 12.3, vehicle.load: full, drive.driver_torque: coasting}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 12.247, duration: 12.3, vehicle.load: full, drive.driver_torque: -863.1}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: tare, drive.driver_torque: coasting}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: tare, drive.driver_torque: 686.4}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: tare, drive.driver_torque: -772.2}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: full, drive.driver_torque: coasting}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: full, drive.driver_torque: 767.2}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 300, speed: 15.492, duration: 10.8, vehicle.load: full, drive.driver_torque: -863.1}
  # sharp curves
  - {drive.edcs.criterion: tolerant, track.curve.radius: 25, speed: 3.536, duration: 30.5, vehicle.load: tare, drive.driver_torque: coasting}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 25, speed: 4.472, duration: 25.0, vehicle.load: full, drive.driver_torque: 767.2}
  - {drive.edcs.criterion: tolerant, track.curve.radius: 50, speed: 6.325, duration: 19.2, vehicle.load: full, drive.driver_torque: -863.1}
  # reverse curves (docs/routes.md): 7 m, 30 m left, 10 or 20 m of tangent, 30 m right,
  # then 32.3 m + 6 s of running for the last bogie's 'on'; the run ends at the route's
  # end. 0.5 m/s^2; coasting at tare and full load, braking at tare
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 5.0, duration: 45.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 50, length: 30, direction: right}}, {tangent: 65}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 10}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: full,
     drive.driver_torque: coasting,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
  - {drive.edcs.criterion: tolerant, track.curve: null, speed: 7.071, duration: 35.0, vehicle.load: tare,
     drive.driver_torque: -772.2,
     track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}}, {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}}, {tangent: 80}]}
seeds: [1, 2, 3, 4, 5]
metrics: [edcs_timing]
