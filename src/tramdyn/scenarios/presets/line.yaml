# A synthetic 2.37 km tram line of the kind found in European cities (docs/routes.md): street
# corners of 25-50 m radius without transition or cant, an S-curve (two 150 m curves, 10 m of
# tangent between) and a reverse curve (50 m and 40 m, 8 m between), larger curves (100-500 m)
# with clothoids and cant on the reserved-track stretches, two stops. The speed limits follow
# from the radii: tramdyn.drive.speed_profile.limits_for_route(route, 50 km/h), i.e. 0.8 m/s^2
# of lateral acceleration not compensated by cant (the paper's upper curving case), rounded
# down to 5 km/h, 50 km/h elsewhere (tests/scenarios/test_line_preset.py checks they agree).
name: line
description: "Synthetic 2.37 km tram line: curves R 25-500 m, S-curve, reverse curve, two stops, speed limits by radius"
vehicle: {name: tram35, load: full}
speed: 8.333333333333334    # 30 km/h at the start
duration: 330.0             # the run ends at the end of the route (about 290 s with the stops)
track:
  route:
    - {tangent: 100}
    - {curve: {radius: 300, length: 80, direction: left, cant: 0.04, transition: 30}}
    - {tangent: 260}
    - {curve: {radius: 150, length: 40, direction: right, cant: 0.03, transition: 20}}  # S-curve
    - {tangent: 10}
    - {curve: {radius: 150, length: 40, direction: left, cant: 0.03, transition: 20}}
    - {tangent: 220}        # stop 1 at 800 m
    - {curve: {radius: 25, length: 32, direction: right}}                               # street corner
    - {tangent: 160}
    - {curve: {radius: 50, length: 25, direction: left}}                                # reverse curve
    - {tangent: 8}
    - {curve: {radius: 40, length: 20, direction: right}}
    - {tangent: 300}
    - {curve: {radius: 100, length: 60, direction: left}}
    - {tangent: 240}        # stop 2 at 1650 m
    - {curve: {radius: 500, length: 100, direction: right, cant: 0.02, transition: 20}}
    - {tangent: 200}
    - {curve: {radius: 200, length: 60, direction: left, cant: 0.05, transition: 25}}
    - {tangent: 180}
  irregularity: {level: low, seed: 1, band: [3.0, 150.0]}
drive:
  mode: edcs
  speed_profile:
    limits:                  # [s of the leading axle (m), limit (m/s)]
      - [0, 13.88888888888889]      # 50 km/h
      - [500, 11.11111111111111]    # 40 km/h: S-curve, R 150 m, cant 30 mm
      - [670, 13.88888888888889]    # 50 km/h
      - [889, 4.166666666666666]    # 15 km/h: R 25 m
      - [922, 13.88888888888889]    # 50 km/h
      - [1081, 5.555555555555555]   # 20 km/h: reverse curve, R 50 m and 40 m
      - [1135, 13.88888888888889]   # 50 km/h
      - [1434, 8.333333333333332]   # 30 km/h: R 100 m
      - [1495, 13.88888888888889]   # 50 km/h
    # the paper's braking case: 0.9 m/s^2 (section 4.3); the same for traction (assumed); the
    # jerk limit of 1 m/s^3 is an assumed comfort value for standing passengers
    acceleration: 0.9
    deceleration: 0.9
    jerk: 1.0
    stops: [[800, 20.0], [1650, 20.0]]   # [s (m), dwell (s)]
solver: {time_step: null, output_rate: 100.0}
contact: {creep_law: she}
