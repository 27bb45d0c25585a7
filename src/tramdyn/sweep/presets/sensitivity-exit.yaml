# Paper, section 4.3.2 (Barbera et al. 2014): curve exit with the electric shaft off.
# The sensitivity grid of the speed threshold: curve radius 25-200 m at lateral accelerations
# 0.5 and 0.8 m/s^2 (speed = sqrt(a R)), tare and full load, track irregularity (none and ERRI
# B176 high), driver torque coasting, traction and braking at 0.9 m/s^2: 8 x 6 x 2 = 96 cases.
# Each case runs until the last bogie (its trailing axle 32.3 m behind the first axle) has been
# 4 s on the tangent after the 50 m curve, so that whole 2 s averaging windows lie in the curve
# and after it: duration ~ 5 s + (7 m + 35 m + 50 m) / speed.
# Driver torque per wheel for 0.9 m/s^2 (traction +, braking -): mass x 0.9 m/s^2 x wheel
# radius / motored wheels, every wheel has a hub motor. tram35: tare 41600 kg x 0.9 x 0.33 m / 16
# = 772.2 N m, full 46498.5 kg x 0.9 x 0.33 m / 16 = 863.1 N m; module-a carries one bogie's
# share (10400 / 11624.6 kg on 4 wheels) and needs the same torques. Wheel inertia is left out
# (it adds about 1 % to the translating mass). The paper gives no traction level: traction uses
# the braking value. The cases run at constant speed (the speed control absorbs the 0.9 m/s^2),
# so each keeps its lateral acceleration while the torque acts throughout.
name: sensitivity-exit
description: "Speed-threshold sensitivity, curve exit, shaft off (Barbera et al. 2014, 4.3.2)"
base: edcs
set: {drive.mode: irw}
grid:
  track.irregularity.level: [none, high]
linked:
  operating_point:                  # radius, speed sqrt(a R), duration
    - {track.curve.radius: 25, speed: 3.536, duration: 31.0}  # 0.5 m/s^2
    - {track.curve.radius: 25, speed: 4.472, duration: 25.6}  # 0.8 m/s^2
    - {track.curve.radius: 50, speed: 5.0, duration: 23.4}  # 0.5 m/s^2
    - {track.curve.radius: 50, speed: 6.325, duration: 19.5}  # 0.8 m/s^2
    - {track.curve.radius: 100, speed: 7.071, duration: 18.0}  # 0.5 m/s^2
    - {track.curve.radius: 100, speed: 8.944, duration: 15.3}  # 0.8 m/s^2
    - {track.curve.radius: 200, speed: 10.0, duration: 14.2}  # 0.5 m/s^2
    - {track.curve.radius: 200, speed: 12.649, duration: 12.3}  # 0.8 m/s^2
  load_and_driver_torque:           # coasting, traction, braking at 0.9 m/s^2 (see the top)
    - {vehicle.load: tare, drive.driver_torque: coasting}
    - {vehicle.load: tare, drive.driver_torque: 772.2}    # traction
    - {vehicle.load: tare, drive.driver_torque: -772.2}   # braking
    - {vehicle.load: full, drive.driver_torque: coasting}
    - {vehicle.load: full, drive.driver_torque: 863.1}    # traction
    - {vehicle.load: full, drive.driver_torque: -863.1}   # braking
metrics: [run_kind, speed_difference_average]
