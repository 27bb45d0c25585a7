# How much of the paper's conclusions survives what the paper does not give (issue 16, item 5).
# Run (a local Dask cluster of 2 workers; --scheduler tcp://HOST:PORT for a cluster):
#   tramdyn sweep docs/studies/robustness.yaml --out out-robustness
# writes out-robustness/conclusions.{csv,md,png} beside the sweep's table (tramdyn.sweep.conclusions).
#
# Each point runs the reproduction's cases of C1-C4 with the point's overrides: the tangent pair
# over 10 irregularity seeds (C1), the Fig. 5 sweep R 25-500 m, solid and IRW (C2, C3), and the
# full-load EDCS case in three modes over the 10 seeds (C4): 74 runs of the 35 m tram a point.
#
# Factors and their plausible ranges (docs/reproduce.md, "Robustness"):
#   A  wheel-rail friction mu         0.2 (wet, leaves) - 0.5 (dry, clean); default 0.3
#   B  primary stiffness per axle box  soft kx 7 / ky 5 MN/m - stiff kx 16 / ky 10 MN/m
#      (the published rubber-chevron / conical-spring ranges of docs/vehicle_parameters.md)
#   C  wheel                           new (UNI 3332) - worn (docs/profiles.md)
#   D  gauge / back-to-back            1435 / 1380 mm (standard) - 1445 / 1390 mm (Milan);
#      the wheel planes follow the back-to-back (B/2 + 55 mm)
#   E  load                            tare - full
# Design: the half fraction 2^(5-1) with E = ABCD (resolution V: main effects and two-factor
# interactions are not aliased with each other), 16 corner points, plus the default data set
# (the centre in A and B, the reference tram otherwise). "Share" in the tables is the share of
# these 17 points: a statement about the corners of the box, not a probability.
name: robustness
description: >-
  The paper's conclusions C1-C4 over friction, primary stiffness, wheel wear, gauge and load:
  a 2^(5-1) half fraction plus the default data (17 points, 10 seeds per ensemble).
base: edcs
conclusions: paper
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
cases:
  - {}   # the default data set
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: full}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: tare}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: tare}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: full}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: tare}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: full}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: full}
  - {contact.friction: 0.2, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: tare}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: tare}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: full}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: full}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 7000000.0, vehicle.overrides.suspension.primary.ky: 5000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: tare}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: full}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: tare}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.435, vehicle.overrides.contact.flange_back: 1.38, vehicle.overrides.geometry.wheel_semi_spacing: 0.745, vehicle.load: tare}
  - {contact.friction: 0.5, vehicle.overrides.suspension.primary.kx: 16000000.0, vehicle.overrides.suspension.primary.ky: 10000000.0, vehicle.overrides.profiles.wheel: tram-wheel-worn, vehicle.overrides.contact.gauge: 1.445, vehicle.overrides.contact.flange_back: 1.39, vehicle.overrides.geometry.wheel_semi_spacing: 0.75, vehicle.load: full}
