# How the drive's torque limit moves the EDCS torque threshold's upper bound (docs/sweep.md,
# Results): tram35 at tare with braking 772.2 N m per wheel (0.9 m/s^2), shaft on, in the
# curves of 25, 50 and 100 m at 0.5 m/s^2 (the worst of the sensitivity-entrance grid), with the
# per-wheel torque limit at 2050 N m (the drive set's before issue 18), 3000 and 4000 N m. The current limit
# scales with it (5.12 N m/A, 5 % margin as in the drive set). Run:
#   tramdyn sweep docs/studies/torque-limit.yaml --out out-torque-limit
name: torque-limit-sensitivity
base: edcs
set: {drive.mode: escs, vehicle.load: tare, drive.driver_torque: -772.2, track.irregularity.level: none}
linked:
  operating_point:                  # radius, speed sqrt(a R), duration as sensitivity-entrance
    - {track.curve.radius: 25, speed: 3.536, duration: 14.9}
    - {track.curve.radius: 50, speed: 5.0, duration: 11.4}
    - {track.curve.radius: 100, speed: 7.071, duration: 8.9}
  limit:
    - {drive.overrides: {motor.torque_limit: 2050.0, motor.current_limit: 420.0}}
    - {drive.overrides: {motor.torque_limit: 3000.0, motor.current_limit: 615.0}}
    - {drive.overrides: {motor.torque_limit: 4000.0, motor.current_limit: 820.0}}
metrics: [run_kind, torque_difference_sustained, trailing_torque_difference_max]
