# The EDCS envelope (docs/studies/edcs-envelope.yaml, issue 18) with drive.edcs.criterion
# 'tolerant' in place of the two criteria there: the same 480 cases x seeds (grid, transitions
# in both switching modes, reverse curves, tangents), 480 runs; docs/drive.md, section 9, "The
# whole envelope with tolerant". Written from edcs-envelope.yaml with the criterion replaced
# (the same operating points and durations; tests/sweep/test_study.py checks it case by case).
#   tramdyn sweep docs/studies/edcs-envelope-tolerant.yaml --out out-envelope-tolerant
#   python -m tramdyn.sweep.envelope out-envelope-tolerant
name: edcs-envelope-tolerant
description: EDCS of every bogie of tram35 over radius, speed, load, driver torque,
  criterion (issue 18)
base: edcs
set:
  drive.mode: edcs
linked:
  operating_point:
  - track.curve.radius: 25
    speed: 3.536
    duration: 30.5
  - track.curve.radius: 25
    speed: 4.472
    duration: 25.0
  - track.curve.radius: 50
    speed: 5.0
    duration: 23.0
  - track.curve.radius: 50
    speed: 6.325
    duration: 19.2
  - track.curve.radius: 100
    speed: 7.071
    duration: 17.7
  - track.curve.radius: 100
    speed: 8.944
    duration: 15.0
  - track.curve.radius: 200
    speed: 10.0
    duration: 14.0
  - track.curve.radius: 200
    speed: 12.649
    duration: 12.1
  - track.curve.radius: 300
    speed: 12.247
    duration: 12.3
  - track.curve.radius: 300
    speed: 15.492
    duration: 10.8
  load_and_driver_torque:
  - vehicle.load: tare
    drive.driver_torque: coasting
  - vehicle.load: tare
    drive.driver_torque: 686.4
  - vehicle.load: tare
    drive.driver_torque: -772.2
  - vehicle.load: full
    drive.driver_torque: coasting
  - vehicle.load: full
    drive.driver_torque: 767.2
  - vehicle.load: full
    drive.driver_torque: -863.1
grid:
  drive.edcs.criterion:
  - tolerant
cases:
- drive.edcs.criterion: tolerant
  track.curve.radius: 50
  track.curve.transition: 10.0
  speed: 5.0
  duration: 27.0
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 50
  track.curve.transition: 10.0
  speed: 5.0
  duration: 27.0
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve.radius: 50
  track.curve.transition: 10.0
  speed: 5.0
  duration: 27.0
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 50
  track.curve.transition: 10.0
  speed: 5.0
  duration: 27.0
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve.radius: 100
  track.curve.transition: 10.0
  speed: 7.071
  duration: 20.5
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 100
  track.curve.transition: 10.0
  speed: 7.071
  duration: 20.5
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve.radius: 100
  track.curve.transition: 10.0
  speed: 7.071
  duration: 20.5
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 100
  track.curve.transition: 10.0
  speed: 7.071
  duration: 20.5
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve.radius: 200
  track.curve.transition: 10.0
  speed: 10.0
  duration: 16.0
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 200
  track.curve.transition: 10.0
  speed: 10.0
  duration: 16.0
  vehicle.load: tare
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve.radius: 200
  track.curve.transition: 10.0
  speed: 10.0
  duration: 16.0
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: step
- drive.edcs.criterion: tolerant
  track.curve.radius: 200
  track.curve.transition: 10.0
  speed: 10.0
  duration: 16.0
  vehicle.load: full
  drive.driver_torque: coasting
  drive.edcs.switching: smooth
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: tare
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: full
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: tare
  drive.driver_torque: -772.2
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: tare
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: full
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 5.0
  duration: 45.0
  vehicle.load: tare
  drive.driver_torque: -772.2
  track.route:
  - tangent: 7
  - curve:
      radius: 50
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 50
      length: 30
      direction: right
  - tangent: 65
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: tare
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: full
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: tare
  drive.driver_torque: -772.2
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 10
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: tare
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: full
  drive.driver_torque: coasting
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 7.071
  duration: 35.0
  vehicle.load: tare
  drive.driver_torque: -772.2
  track.route:
  - tangent: 7
  - curve:
      radius: 100
      length: 30
      direction: left
  - tangent: 20
  - curve:
      radius: 100
      length: 30
      direction: right
  - tangent: 80
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: tare
  drive.driver_torque: coasting
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: tare
  drive.driver_torque: 686.4
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: tare
  drive.driver_torque: -772.2
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: full
  drive.driver_torque: coasting
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: full
  drive.driver_torque: 767.2
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 3.536
  duration: 20.0
  vehicle.load: full
  drive.driver_torque: -863.1
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: tare
  drive.driver_torque: coasting
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: tare
  drive.driver_torque: 686.4
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: tare
  drive.driver_torque: -772.2
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: full
  drive.driver_torque: coasting
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: full
  drive.driver_torque: 767.2
- drive.edcs.criterion: tolerant
  track.curve: null
  speed: 15.492
  duration: 10.0
  vehicle.load: full
  drive.driver_torque: -863.1
seeds:
- 1
- 2
- 3
- 4
- 5
metrics:
- edcs_timing
- frictional_energy
- lateral_force_peak
- max_derailment_quotient
- torque_difference_sustained
- trailing_torque_difference_max
