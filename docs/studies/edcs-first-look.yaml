# A first look at the EDCS envelope (issue 18, item 3): the cases that failed on main at
# 73af0a7 and one of each other kind of docs/studies/edcs-envelope.yaml, seed 1, both switch-on
# criteria: 13 cases x 2 = 26 runs (about 3 minutes on one worker). The full envelope (960
# runs, seeds 1-5) is docs/studies/edcs-envelope.yaml. Run and table:
#   tramdyn sweep docs/studies/edcs-first-look.yaml --out out-first-look --workers 1
#   python -m tramdyn.sweep.envelope out-first-look
name: edcs-first-look
description: "EDCS of every bogie of tram35: the failing cases of issue 18 and a few others, seed 1"
base: edcs
set: {drive.mode: edcs}
grid:
  drive.edcs.criterion: [paper, improved]
linked:
  case:
    # the edcs preset (paper, fig. 10): R 100 m, 10 m/s, tare, coasting
    - {duration: 15.0}
    # the edcs-braking preset's driver (fig. 13): braking at entry, traction after the exit
    - {duration: 16.0, variable_speed: true,
       drive.driver_torque: {kind: piecewise, basis: time, ramp: 0.2,
                             windows: [[1.0, 4.8, -772.2], [10.8, 14.6, 772.2]]}}
    # failed on main: R 100 m, 0.8 m/s^2, tare, braking 0.9 m/s^2 (B4 never off)
    - {track.curve.radius: 100, speed: 8.944, duration: 15.0, drive.driver_torque: -772.2}
    # failed on main: R 25 m, 0.5 m/s^2, tare, coasting (B1 off 5.7 s late, B4 never)
    - {track.curve.radius: 25, speed: 3.536, duration: 30.5}
    # failed with the paper's 0.05 rad/s: R 25 m, 0.8 m/s^2, full, traction (B3 on 6.4 s late)
    - {track.curve.radius: 25, speed: 4.472, duration: 25.0, vehicle.load: full,
       drive.driver_torque: 767.2}
    - {track.curve.radius: 50, speed: 5.0, duration: 23.0, drive.driver_torque: -772.2}
    - {track.curve.radius: 200, speed: 12.649, duration: 12.1}
    - {track.curve.radius: 300, speed: 12.247, duration: 12.3, vehicle.load: full,
       drive.driver_torque: 767.2}
    # transitions of 10 m, smooth switching, full load, braking
    - {track.curve.radius: 100, track.curve.transition: 10.0, speed: 7.071, duration: 20.5,
       vehicle.load: full, drive.driver_torque: -863.1, drive.edcs.switching: smooth}
    # reverse curves
    - {track.curve: null, speed: 5.0, duration: 45.0,
       track.route: [{tangent: 7}, {curve: {radius: 50, length: 30, direction: left}},
                     {tangent: 10}, {curve: {radius: 50, length: 30, direction: right}},
                     {tangent: 65}]}
    - {track.curve: null, speed: 7.071, duration: 35.0, drive.driver_torque: -772.2,
       track.route: [{tangent: 7}, {curve: {radius: 100, length: 30, direction: left}},
                     {tangent: 20}, {curve: {radius: 100, length: 30, direction: right}},
                     {tangent: 80}]}
    # tangent track, ERRI B176 high
    - {track.curve: null, speed: 3.536, duration: 20.0, vehicle.load: full,
       drive.driver_torque: 767.2}
    - {track.curve: null, speed: 15.492, duration: 10.0, drive.driver_torque: -772.2}
seeds: [1]
metrics: [edcs_timing, frictional_energy, lateral_force_peak, torque_difference_sustained,
          trailing_torque_difference_max]
