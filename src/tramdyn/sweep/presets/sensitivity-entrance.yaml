# Paper, section 4.3.1 (Barbera et al. 2014): curve entrance with the electric shaft on.
# The sensitivity grid of the torque threshold: curve radius 25-200 m at lateral accelerations
# 0.5 and 0.8 m/s^2 (speed = sqrt(a R)), tare and full load, track irregularity (none and ERRI
# B176 high), driver torque coasting, traction and braking at 0.9 m/s^2: 8 x 6 x 2 = 96 curve
# cases; plus 24 tangent runs with irregularity (2 speeds x 2 seeds x 6 load/torque) that bound
# the threshold from below. Each case's duration lets the last bogie (its trailing axle 32.3 m
# behind the first axle) enter and hold 0.5 s: duration ~ 3 s + (7 m + 35 m) / speed.
# Driver torque per wheel for 0.9 m/s^2 (traction +, braking -): mass x 0.9 m/s^2 x wheel
# radius / motored wheels, every wheel has a hub motor. tram35: tare 41600 kg x 0.9 x 0.33 m / 16
# = 772.2 N m, full 46498.5 kg x 0.9 x 0.33 m / 16 = 863.1 N m; module-a carries one bogie's
# share (10400 / 11624.6 kg on 4 wheels) and needs the same torques. Wheel inertia is left out
# (it adds about 1 % to the translating mass). The paper gives no traction level: traction uses
# the braking value. The cases run at constant speed (the speed control absorbs the 0.9 m/s^2),
# so each keeps its lateral acceleration while the torque acts throughout.
name: sensitivity-entrance
description: "Torque-threshold sensitivity, curve entrance, shaft on (Barbera et al. 2014, 4.3.1)"
base: edcs
set: {drive.mode: escs}
grid:
  track.irregularity.level: [none, high]
linked:
  operating_point:                  # radius, speed sqrt(a R), duration
    - {track.curve.radius: 25, speed: 3.536, duration: 14.9}  # 0.5 m/s^2
    - {track.curve.radius: 25, speed: 4.472, duration: 12.4}  # 0.8 m/s^2
    - {track.curve.radius: 50, speed: 5.0, duration: 11.4}  # 0.5 m/s^2
    - {track.curve.radius: 50, speed: 6.325, duration: 9.6}  # 0.8 m/s^2
    - {track.curve.radius: 100, speed: 7.071, duration: 8.9}  # 0.5 m/s^2
    - {track.curve.radius: 100, speed: 8.944, duration: 7.7}  # 0.8 m/s^2
    - {track.curve.radius: 200, speed: 10.0, duration: 7.2}  # 0.5 m/s^2
    - {track.curve.radius: 200, speed: 12.649, duration: 6.3}  # 0.8 m/s^2
  load_and_driver_torque:           # coasting, traction, braking at 0.9 m/s^2 (see the top)
    - {vehicle.load: tare, drive.driver_torque: coasting}
    - {vehicle.load: tare, drive.driver_torque: 772.2}    # traction
    - {vehicle.load: tare, drive.driver_torque: -772.2}   # braking
    - {vehicle.load: full, drive.driver_torque: coasting}
    - {vehicle.load: full, drive.driver_torque: 863.1}    # traction
    - {vehicle.load: full, drive.driver_torque: -863.1}   # braking
cases:                              # tangent, ERRI B176 high
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: coasting}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: 772.2}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: -772.2}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: coasting}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: 863.1}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: -863.1}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: coasting}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: 772.2}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: -772.2}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: coasting}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: 863.1}
  - {track.curve: null, speed: 3.536, duration: 17.0, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: -863.1}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: coasting}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: 772.2}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: tare, drive.driver_torque: -772.2}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: coasting}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: 863.1}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 1,
     vehicle.load: full, drive.driver_torque: -863.1}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: coasting}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: 772.2}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: tare, drive.driver_torque: -772.2}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: coasting}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: 863.1}
  - {track.curve: null, speed: 12.649, duration: 4.7, track.irregularity.seed: 2,
     vehicle.load: full, drive.driver_torque: -863.1}
metrics: [run_kind, trailing_torque_difference_max, torque_difference_sustained]
