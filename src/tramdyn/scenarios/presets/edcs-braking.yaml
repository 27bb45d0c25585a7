# Paper, section 5, figure 13: the edcs case with a braking torque while the first bogie enters
# the curve (1 to 4.8 s) and a traction torque after the vehicle has left it (10.8 to 14.6 s),
# variable speed from 36 km/h. 772 N m per wheel is 0.9 m/s^2 for the 41.6 t tare tram on
# 16 wheels of 0.33 m: 41600 kg x 0.9 m/s^2 x 0.33 m / 16.
name: edcs-braking
description: "Electronic differential with braking at curve entry and traction after exit (Barbera et al. 2014, fig. 13)"
vehicle: {name: tram35, load: tare}
speed: 10.0                 # 36 km/h at the start
duration: 16.0
variable_speed: true
track:
  approach: 7.0
  curve: {radius: 100.0, length: 50.0, direction: left, cant: 0.0, transition: 0.0}
  irregularity: {level: high, seed: 1, band: [3.0, 150.0]}
drive:
  mode: edcs
  edcs: {criterion: paper}   # the paper's switch-on criterion (the drive set's default: tolerant)
  driver_torque:
    kind: piecewise
    basis: time
    ramp: 0.2
    windows: [[1.0, 4.8, -772.0], [10.8, 14.6, 772.0]]
solver: {time_step: null, output_rate: 200.0}
contact: {creep_law: she}
