# Paper, section 5, figures 10-12: the electronic differential on a short tangent, a 50 m
# curve of 100 m radius and a final tangent, 36 km/h, ERRI B176 high, tare (figure 10;
# --set vehicle.load=full for figures 11-12).
name: edcs
description: "Electronic differential: tangent, 50 m of R 100 m, tangent; 36 km/h, ERRI high, tare (Barbera et al. 2014, figs. 10-12)"
vehicle: {name: tram35, load: tare}
speed: 10.0                 # 36 km/h
duration: 15.0
track:
  approach: 7.0             # the first axle enters the curve at 0.7 s
  curve: {radius: 100.0, length: 50.0, direction: left, cant: 0.0, transition: 0.0}
  irregularity: {level: high, seed: 1, band: [3.0, 150.0]}
# the paper's switch-on criterion (the drive set's default is 'tolerant', docs/drive.md section 9)
drive: {mode: edcs, driver_torque: coasting, edcs: {criterion: paper}}
solver: {time_step: null, output_rate: 200.0}
contact: {creep_law: she}
