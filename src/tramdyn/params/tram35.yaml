# Reference tram of Barbera et al. (VSD 2014): 35 m, 7 carbodies A-B-A-B-A-B-A, 4 bogies, 8 axles,
# 57 kN mean axle load at full load. Public data of the vehicle it most likely is (the AnsaldoBreda
# "Sirio" of ATM Milan, series 7100) where they exist; stated assumptions elsewhere.
# Every leaf: {value, unit (SI, exactly as the loader expects), source}. A source starts with a
# key of `sources:` or with "assumption:". Arithmetic behind the numbers: docs/vehicle_parameters.md.
# Element counts: primary 4 per bogie (one per axle end), secondary 2 per bogie (one per side),
# anti-roll bar, lateral damper, traction rod and bump stop 1 per bogie, yaw damper 2 per bogie
# (one per side), articulation 1 per joint between neighbouring carbodies.

name: tram35
description: >-
  Reference tram of Barbera et al. 2014 (very likely the AnsaldoBreda Sirio, ATM Milan series
  7100): seven carbodies A-B-A-B-A-B-A on four bogies with independently rotating wheels driven
  by wheel-hub motors; 35.35 m, tare 41.6 t, full load 46.5 t (57.0 kN mean axle load).

sources:
  barbera2014: >-
    Barbera, Bucca, Corradi, Facchinetti, Mapelli, "Electronic differential for tramcar bogies:
    system development and performance evaluation by means of numerical simulation",
    Vehicle System Dynamics 52(9) 2014; section 1 (7 carbodies, 4 bogies, 8 axles, 35 m,
    57 kN mean axle load), section 3.1 (modules A and B)
  atm7100: >-
    "Tram ATM serie 7100", it.wikipedia.org, infobox (data from Ferrari, op. cit., p. 30):
    length 35.350 m, width 2.400 m, height 3.414 m, floor 350 mm above rail, bogie wheelbase
    1.700 m, tare mass 41.6 t, wheel diameter 660 mm, 71 seats + 214 standing, gauge 1445 mm,
    4 x 106 kW, 70 km/h; carbodies 1, 3, 5, 7 on a bogie, 2, 4, 6 suspended between them
  milanotram: >-
    milanotram.com/Tecnica7100.htm: Sirio for Milan, seven carbodies on four bogies, fully
    low floor at 350 mm, 35.35 m, welded steel carbody 2.4 m wide, 285 passengers (71 seated)
  sirio: >-
    "Sirio (tram)", en.wikipedia.org: ATM Milan 7100 series seven sections 35.35 m; 7500 series
    "Sirietto" five sections 25.15 m; both 2.40 m wide
  tram_setup: >-
    tramdyn.profiles.library.TRAM_SETUP: tram wheel in the 60R2 grooved rail, gauge 1435 mm
    measured 14 mm below the rail top, back-to-back 1380 mm, vertical rails, r0 = 0.33 m
  italian_gauge: >-
    "Track gauge in Italy" (dbpedia.org/resource/Track_gauge_in_Italy; it.wikipedia "Scartamento
    in Italia"): the law of 28 July 1879 defined the normal gauge as 1500 mm between the rail
    centres, i.e. 1445 mm between the inner faces; 1435 mm replaced it from the 1930s, the
    Milan tramway network still has 1445 mm
  spurmass: >-
    "Spurmaß", de.wikipedia.org (citing EN 15313 and the BOStrab Technische Regeln
    Spurführung): the wheelset gauge (Spurmaß, between the flange faces 10 mm from the
    running circle, 1410-1426 mm for a standard-gauge wheelset) plus the play (Spurspiel)
    gives the track gauge (plus about 1 mm from the different measuring heights)
  metro2020: >-
    "Modelling ambient vibration responses induced by operation of metro train on curved rail
    segment with small curvature radius", Mathematical Problems in Engineering 2020, article
    1584624, Table 6 (metro car: primary per axle box kx 6.6-10.6 MN/m, ky 5.2-7.8 MN/m,
    kz 1.7 MN/m; bogie frame 2.56-3.42 t); used only as an order-of-magnitude cross-check
  freudenberg_conical: >-
    "Springs last longer", Railway Gazette International (railwaygazette.com/news/
    springs-last-longer/31748.article): Freudenberg Schwab conical rubber primary spring,
    vertical 550 N/mm, transverse 6000 N/mm, longitudinal 10000 N/mm (ratio 1:11:18, "twice
    the values previously achieved by standard springs")
  metalastik_chevron: >-
    Trelleborg Metalastik chevron springs: data sheet "Metalastik type Chevron Springs"
    (applications LRV, metro, freight, coaches, locomotives; axle-box loads 16-120 kN,
    vertical deflections 12-100 mm; three modes of flexibility, vertical, longitudinal,
    lateral) and the Istanbul LRV press note (hancock.net.nz/2009/10/06/rail-bogie-springs:
    fitted in pairs between axle and bogie frame, over 50 types)
  chevron_steering: >-
    abstract of a paper on primary suspensions with chevron rubber springs
    (ec.newdu.com/h2335109.html): self-steering bogies can reduce the horizontal stiffness
    of the primary suspension to half of that of conventional bogies at the same running
    stability
  davis_area: >-
    A. A. Trani, CEE 3604 Rail Transportation, addendum "Rail resistance equations" (Virginia
    Tech), slide 3: modified Davis equation of AREA Committee 16,
    R [lb/ton] = 0.6 + 20/w + 0.01 V + K V^2/(w n), w short tons per axle, n axles, V mph

layout: [A, B, A, B, A, B, A]
axles: irw

profiles:
  wheel: tram-wheel
  rail: 60r2

contact:
  gauge:
    value: 1.445
    unit: "m"
    source: >-
      atm7100 and sirio (the Milan network and its Sirio cars: 1445 mm; italian_gauge: the
      1500 mm between rail centres of the Italian law of 1879, kept by the Milan tramway),
      measured like tram_setup's 14 mm below the rail top
  gauge_height:
    value: 0.014
    unit: "m"
    source: "tram_setup"
  flange_back:
    value: 1.390
    unit: "m"
    source: >-
      spurmass rule gauge = wheelset gauge + play, the wheelset gauge being the back-to-back
      plus two flange thicknesses: tram_setup's play (1435 - 1380 - 2 x 22 = 11 mm with the
      tram wheel's 22 mm flange) kept on the 1445 mm gauge, 1445 - 44 - 11 = 1390 mm. The
      flange then sits in the 36 mm 60R2 groove as in tram_setup: 5.5 mm to the gauge face,
      8.5 mm to the guard (at the gauge height), so the gauge face guides; the groove admits
      back-to-backs of 1373-1401 mm (gauge - 2 groove ... gauge - 2 flange), gauge-face
      guidance needs more than 1387 mm (gauge - groove - flange); tram_setup's 1380 mm on
      this gauge would put the flange back 3.5 mm from the guard (guard guidance on straight
      track, contact 5 mm off the taping line). Milan's own wheelset data were not found
  inclination:
    value: 0.0
    unit: "-"
    source: "tram_setup (grooved rails laid vertical)"
  nominal_radius:
    value: 0.33
    unit: "m"
    source: "atm7100 (wheel diameter 660 mm); equal to tram_setup r0"
  friction:
    value: 0.3
    unit: "-"
    source: >-
      assumption: dry steel on steel, the usual wheel-rail value (also the Manchester contact
      benchmark's); no value given in barbera2014
  shear_modulus:
    value: 8.2e+10
    unit: "Pa"
    source: "assumption: wheel and rail steel, E = 210 GPa, nu = 0.28, G = E/(2(1+nu)) = 82 GPa"
  poisson:
    value: 0.28
    unit: "-"
    source: "assumption: wheel and rail steel"
  damping_ratio:
    value: 0.1
    unit: "-"
    source: >-
      assumption: damping ratio of each patch's linearised Hertz spring (k_n = 1.5 C_H delta^0.5,
      c_n = 2 zeta sqrt(k_n m), m half the axle's mass; docs/model.md, Contact). The rails of
      this model are rigid, so the damping that rail pads and the wheel and rail structures give
      the unsprung mass on its contact springs is put here. 0.1 (restitution coefficient of the
      linear spring exp(-pi zeta/sqrt(1-zeta^2)) = 0.73) is the smallest ratio, in steps of
      0.05, that brings the ~160 Hz ring-down of a flange impact below 10 % of its loudest cycle
      within 5 cycles (0.05: 20 %; undamped: 61 %), so the contact stays as close to the
      elastic Hertz law as that allows (docs/validation.md, contact damping)

bodies:
  carbody_a:
    mass:
      value: 3241.5
      unit: "kg"
      source: >-
        assumption: the middle modules A (carbodies 3 and 5). Tare 41600 kg (atm7100) minus
        4 running gears of 4020 kg = 25520 kg of carbodies; the two end modules carry 700 kg
        of end equipment each more (carbody_end.mass), the remaining 24120 kg are shared at
        equal mass per metre over the 35.35 m (682.3 kg/m): 4.75 m x 682.3 kg/m = 3241 kg,
        3241.5 kg so that 2 x 3941.5 + 2 x 3241.5 + 3 x 3718 = 25520 kg
        (docs/vehicle_parameters.md)
    roll_inertia:
      value: 4150.0
      unit: "kg m^2"
      source: "assumption: uniform box m (W^2 + H^2)/12, W = 2.4 m (atm7100), body height H = 3.1 m"
    pitch_inertia:
      value: 8690.0
      unit: "kg m^2"
      source: "assumption: uniform box m (L^2 + H^2)/12, L = 4.75 m, H = 3.1 m"
    yaw_inertia:
      value: 7650.0
      unit: "kg m^2"
      source: "assumption: uniform box m (L^2 + W^2)/12, L = 4.75 m, W = 2.4 m"
    cg_height:
      value: 1.60
      unit: "m"
      source: >-
        assumption: body from about 0.25 m to 3.3 m above rail (floor 0.35 m, height 3.414 m
        with roof equipment, atm7100); heavy floor structure and roof equipment give a centre
        of gravity a little below mid-height
    length:
      value: 4.75
      unit: "m"
      source: >-
        atm7100 and sirio, derived: 7 sections 35.35 m minus 5 sections 25.15 m gives
        L_A + L_B = 10.2 m; 4 L_A + 3 L_B = 35.35 m gives L_A = 4.75 m (end and middle A modules
        taken equal, carbody_end.length; lengths include the share of the articulation gaps)
  carbody_b:
    mass:
      value: 3718.0
      unit: "kg"
      source: >-
        assumption: equal mass per metre as carbody_a, 5.45 m x 682.3 kg/m = 3718 kg
    roll_inertia:
      value: 4760.0
      unit: "kg m^2"
      source: "assumption: uniform box m (W^2 + H^2)/12, W = 2.4 m, H = 3.1 m"
    pitch_inertia:
      value: 12180.0
      unit: "kg m^2"
      source: "assumption: uniform box m (L^2 + H^2)/12, L = 5.45 m, H = 3.1 m"
    yaw_inertia:
      value: 10990.0
      unit: "kg m^2"
      source: "assumption: uniform box m (L^2 + W^2)/12, L = 5.45 m, W = 2.4 m"
    cg_height:
      value: 1.60
      unit: "m"
      source: "assumption: as carbody_a"
    length:
      value: 5.45
      unit: "m"
      source: "atm7100 and sirio, derived: L_B = 10.2 m - L_A = 5.45 m (see carbody_a.length)"
  carbody_end:
    mass:
      value: 3941.5
      unit: "kg"
      source: >-
        assumption: the end modules A (carbodies 1 and 7): a middle module A (3241.5 kg)
        plus 700 kg of end equipment. Front of this one-directional car (milanotram): driver's
        cab with desk, controls, seat, partition and its own air conditioning (about 400 kg)
        and the end structure (crash absorbers and anti-climber, folding coupler, front mask;
        about 500 kg), about 900 kg; rear: the end structure and a shunting desk, about
        500 kg. One carbody_end serves both ends, so each gets the mean, 700 kg. Not from a
        public source: no mass data of the Sirio modules were found
    roll_inertia:
      value: 5050.0
      unit: "kg m^2"
      source: >-
        assumption: uniform box m (W^2 + H^2)/12, W = 2.4 m, H = 3.1 m (the end equipment
        taken spread like the rest of the body)
    pitch_inertia:
      value: 10570.0
      unit: "kg m^2"
      source: >-
        assumption: uniform box m (L^2 + H^2)/12, L = 4.75 m, H = 3.1 m; the 700 kg at the
        outer end (about 2 m from the centre) would add about 900 kg m^2 and move the centre
        of mass about 0.35 m outwards, both neglected (the bogie under the module centre
        carries the module's weight either way)
    yaw_inertia:
      value: 9300.0
      unit: "kg m^2"
      source: "assumption: uniform box m (L^2 + W^2)/12, L = 4.75 m, W = 2.4 m (as pitch_inertia)"
    cg_height:
      value: 1.60
      unit: "m"
      source: "assumption: as carbody_a"
    length:
      value: 4.75
      unit: "m"
      source: >-
        assumption: as carbody_a (atm7100 and sirio give only L_A + L_B = 10.2 m and
        2 L_end + L_B = 14.95 m, so one length must be assumed; end and middle modules A are
        taken equal)
  bogie:
    mass:
      value: 1500.0
      unit: "kg"
      source: >-
        assumption: frame of a low-floor IRW bogie with brake units, magnetic track brakes and
        the lower half of the secondary springs (metro2020 frames 2.56-3.42 t for heavier cars)
    roll_inertia:
      value: 900.0
      unit: "kg m^2"
      source: "assumption: side beams outboard of the wheels at about +-1.0 m, radius of gyration 0.77 m"
    pitch_inertia:
      value: 800.0
      unit: "kg m^2"
      source: "assumption: frame about 2.5 m long, radius of gyration 0.73 m"
    yaw_inertia:
      value: 1700.0
      unit: "kg m^2"
      source: "assumption: flat frame, yaw = roll + pitch (perpendicular-axis theorem)"
    cg_height:
      value: 0.45
      unit: "m"
      source: "assumption: frame between axle height (0.33 m) and the 0.35 m floor's underframe"
  axle:
    mass:
      value: 700.0
      unit: "kg"
      source: >-
        assumption: cranked axle bridge (about 400 kg) plus the two wheel-hub motor stators,
        bearings and brake discs' non-rotating parts (about 150 kg each)
    roll_inertia:
      value: 250.0
      unit: "kg m^2"
      source: >-
        assumption: axle body alone (stators 2 x 150 kg at +-0.62 m, 115 kg m^2, bridge about
        65 kg m^2, bearings and brake parts at the ends); without the wheels, which the model
        adds (bodies.wheel.diametral_inertia and mass at +-geometry.wheel_semi_spacing)
    yaw_inertia:
      value: 250.0
      unit: "kg m^2"
      source: "assumption: as roll_inertia (mass spread along the axle)"
  wheel:
    mass:
      value: 280.0
      unit: "kg"
      source: >-
        assumption: resilient 660 mm tram wheel (about 200 kg) plus the rotor of its wheel-hub
        motor (about 80 kg)
    spin_inertia:
      value: 10.0
      unit: "kg m^2"
      source: >-
        assumption: the wheel without its motor rotor: rim and tyre about 100 kg at 0.30 m
        (9 kg m^2) + web and hub (1 kg m^2); the hub-motor rotor (80 kg at about 0.25 m,
        5 kg m^2) is the drive set's motor.rotor_inertia, which the simulation adds in every
        mode (until issue 15 this value was 15 kg m^2 with the rotor in it)
    diametral_inertia:
      value: 7.7
      unit: "kg m^2"
      source: >-
        assumption: wheel and rotor about a diameter through their centre of mass: half of
        their 15 kg m^2 spin inertia (thin ring and disc, perpendicular-axis theorem) + the
        0.1 m wide rim's m w^2/12 = 280 kg x 0.01 m^2/12 = 0.2 kg m^2

geometry:
  wheelbase:
    value: 1.70
    unit: "m"
    source: "atm7100 (passo dei carrelli 1700 mm)"
  bogie_offset:
    value: 0.0
    unit: "m"
    source: "assumption: bogie centred under its module A carbody"
  wheel_semi_spacing:
    value: 0.750
    unit: "m"
    source: >-
      assumption: each wheel's centre of mass (wheel and rotor) in the plane of its taping
      line, half the taping-line distance of the wheelset: flange_back/2 + 55 mm
      (tram-wheel profile) = 0.750 m
  primary_semi_spacing:
    value: 1.00
    unit: "m"
    source: >-
      assumption: axle-bridge ends outboard of the wheels (contact points at +-0.75 m) inside
      the 2.4 m body (atm7100)
  secondary_semi_spacing:
    value: 0.95
    unit: "m"
    source: "assumption: secondary springs on the bogie side beams, inside the 2.4 m body"
  secondary_longitudinal_semi_spacing:
    value: 0.40
    unit: "m"
    source: >-
      assumption: two secondary springs per side at ±0.40 m along the bogie (within the
      1.7 m wheelbase), as on low-floor tram bogies with a spring pair per side beam; they
      give the carbody its pitch stiffness on the bogie (2 kz (0.40 m)^2 for the two sides)
  secondary_height:
    value: 0.60
    unit: "m"
    source: >-
      assumption: springs between the side beams (about 0.45 m) and the carbody underframe
      beside the wheel housings
  articulation_height:
    value: 0.30
    unit: "m"
    source: "assumption: floor-level joint in the underframe below the 0.35 m floor (atm7100)"
  yaw_damper_semi_spacing:
    value: 1.00
    unit: "m"
    source: "assumption: longitudinal dampers on the outside of the side beams"

suspension:
  primary:
    kx:
      value: 1.0e+7
      unit: "N/m"
      source: >-
        freudenberg_conical, metro2020 and metalastik_chevron: rubber primaries per axle box
        10 MN/m (conical spring), 6.6-10.6 MN/m (metro car); as multiples of kz, 3.9-6.2 kz
        (metro car), about 9 kz (standard conical springs) to 18 kz (the new one), i.e.
        7-32 MN/m with this kz. 10 MN/m = 5.6 kz: a non-steering bogie (barbera2014 section
        2: parallel axles) of a light vehicle, the low half of the range; yaw stiffness per
        axle 2 kx b^2 = 20 MN m/rad at the 1.0 m semi-spacing. Not chosen for the paper's
        figure 5: over 7-16 MN/m its force crossover moves 429-468 m and its power crossover
        stays beyond 500 m (docs/vehicle_parameters.md); halved stiffness is a self-steering
        design (chevron_steering)
    ky:
      value: 6.0e+6
      unit: "N/m"
      source: >-
        freudenberg_conical and metro2020: 6.0 MN/m (conical spring), 5.2-7.8 MN/m (metro
        car); as multiples of kz 3.1-4.6 (metro car), about 5.5 (standard conical springs)
        to 11 (the new one), i.e. 5.5-20 MN/m with this kz; 6 MN/m = 3.3 kz, the low end:
        lateral play in the axle guidance of a tram bogie with independent wheels
    kz:
      value: 1.8e+6
      unit: "N/m"
      source: >-
        metalastik_chevron (chevron primaries for axle-box loads of 16-120 kN with 12-100 mm
        vertical deflection; LRVs among their uses) and metro2020 (1.7 MN/m): the stiff end,
        static deflection 12.4 mm under the mean 22.3 kN per axle box at full load
        ((57.0 kN - unsprung 12.4 kN per axle)/2; 11.4 mm on the end bogies, 13.4 mm on the
        middle ones): a 350 mm floor over the bogie leaves little primary travel
    cx:
      value: 1.3e+4
      unit: "N s/m"
      source: "assumption: rubber loss factor 0.12, c = 0.12 kx/omega at 15 Hz"
    cy:
      value: 7.6e+3
      unit: "N s/m"
      source: "assumption: rubber loss factor 0.12, c = 0.12 ky/omega at 15 Hz"
    cz:
      value: 2.9e+3
      unit: "N s/m"
      source: "assumption: rubber loss factor 0.12, c = 0.12 kz/omega at the 12 Hz bogie bounce"
  secondary:
    kx:
      value: 3.0e+5
      unit: "N/m"
      source: "assumption: coil spring shear, 0.4 kz; traction is carried by the traction rod"
    ky:
      value: 3.0e+5
      unit: "N/m"
      source: >-
        assumption: coil spring shear, 0.4 kz; carbody lateral mode about 1.4 Hz on
        2 x 3e5 N/m per bogie
    kz:
      value: 7.5e+5
      unit: "N/m"
      source: >-
        assumption: static deflection 50 mm under 37.3 kN per spring at full load
        (7605 kg of carbody and payload per bogie, 2 springs); carbody bounce about 2 Hz with
        the primary in series
    cx:
      value: 1.0e+3
      unit: "N s/m"
      source: "assumption: coil spring internal damping only"
    cy:
      value: 1.0e+3
      unit: "N s/m"
      source: "assumption: coil spring internal damping only; lateral damping is the lateral damper"
    cz:
      value: 2.0e+4
      unit: "N s/m"
      source: >-
        assumption: vertical damper per side, damping ratio 0.2 of the carbody bounce
        (2 x 0.2 x sqrt(1.24e6 N/m x 7605 kg)/2 springs)
  anti_roll_bar:
    roll_stiffness:
      value: 2.0e+6
      unit: "N m/rad"
      source: >-
        assumption: about 1.5 times the secondary springs' own roll stiffness
        (2 x 7.5e5 N/m x 0.95^2 m^2 = 1.35e6 N m/rad), usual for a high roof-equipped tram body
  lateral_damper:
    damping:
      value: 3.0e+4
      unit: "N s/m"
      source: "assumption: one per bogie, damping ratio 0.22 of the 1.4 Hz carbody lateral mode"
  yaw_damper:
    damping:
      value: 2.0e+4
      unit: "N s/m"
      source: >-
        assumption: one per side; IRW bogies do not hunt, so a modest value; set 0 to remove
  traction_rod:
    stiffness:
      value: 8.0e+6
      unit: "N/m"
      source: "assumption: rubber-bushed rod, 1.5 mm under a 12 kN bogie tractive effort"
    damping:
      value: 2.0e+4
      unit: "N s/m"
      source: "assumption: bush loss factor 0.15 at 10 Hz, c = 0.15 k/omega"
  bump_stop:
    clearance:
      value: 0.035
      unit: "m"
      source: "assumption: lateral free play bogie-carbody 30-40 mm (issue 5), middle value"
    stiffness:
      value: 2.0e+6
      unit: "N/m"
      source: "assumption: rubber stop, 10 mm deflection under 20 kN once in contact"
  articulation:
    translational_stiffness:
      value: 1.0e+8
      unit: "N/m"
      source: >-
        assumption: stiff elastic bushing in place of a spherical joint; 0.23 mm under the
        23 kN full-load vertical share of a B carbody, 0.3 mm under a 30 kN braking force
    translational_damping:
      value: 2.0e+5
      unit: "N s/m"
      source: >-
        assumption: damping ratio about 0.2 of the joint mode (34 Hz with the 2.2 t reduced
        mass of an A and a B carbody)
    roll_stiffness:
      value: 5.0e+6
      unit: "N m/rad"
      source: >-
        assumption: roll coupling (floor joint plus roof link) that carries the roll of the
        suspended B carbodies; 80 times their gravitational roll softening m g dh = 6e4 N m/rad
    pitch_stiffness:
      value: 2.0e+6
      unit: "N m/rad"
      source: >-
        assumption: small (a pivot), but 30 times m g dh so that the chain's carbody pitch is
        stable: the secondary suspension of this schema has no longitudinal spread
    yaw_stiffness:
      value: 1.0e+4
      unit: "N m/rad"
      source: >-
        assumption: pivot; gangway bellows only, 2 kN m at the 0.2 rad between carbodies in a
        25 m curve
    roll_damping:
      value: 2.0e+4
      unit: "N m s/rad"
      source: "assumption: damping ratio about 0.1 of the 7 Hz B-carbody roll mode"
    pitch_damping:
      value: 3.0e+4
      unit: "N m s/rad"
      source: "assumption: damping ratio about 0.1 of the joint pitch mode"
    yaw_damping:
      value: 1.0e+4
      unit: "N m s/rad"
      source: "assumption: bellows and friction only"

loads:
  tare:
    payload_a:
      value: 0.0
      unit: "kg"
      source: "atm7100 (tare 41.6 t is the empty vehicle)"
    payload_b:
      value: 0.0
      unit: "kg"
      source: "atm7100 (tare 41.6 t is the empty vehicle)"
    payload_end:
      value: 0.0
      unit: "kg"
      source: "atm7100 (tare 41.6 t is the empty vehicle)"
  full:
    payload_a:
      value: 658.0
      unit: "kg"
      source: >-
        barbera2014 (57 kN mean axle load): full mass 8 x 57000 N / 9.80665 m/s^2 = 46499 kg,
        payload 4899 kg (about 70 passengers of 70 kg, the 71 seats of atm7100) shared by floor
        length, 138.6 kg/m x 4.75 m
    payload_b:
      value: 755.5
      unit: "kg"
      source: >-
        barbera2014 (57 kN mean axle load): 138.6 kg/m x 5.45 m, rounded so that
        4 x 658 + 3 x 755.5 = 4898.5 kg
    payload_end:
      value: 658.0
      unit: "kg"
      source: >-
        barbera2014 (57 kN mean axle load): as payload_a, 138.6 kg/m x 4.75 m; the floor the
        cab takes from passengers at the front (about 1.2 m, 170 kg) is neglected (below 2 %
        of the end bogie's load)
running_resistance:
  a:
    value: 848.0
    unit: "N"
    source: >-
      davis_area at full load, W = 46.5 t = 51.26 short tons, n = 8: (0.6 W + 20 n) lb =
      190.8 lb = 848 N (1.86 N/kN)
  b:
    value: 5.1
    unit: "N s/m"
    source: "davis_area at full load: 0.01 W lb/mph = 0.513 lb/mph = 5.1 N s/m"
  c:
    value: 3.9
    unit: "N s^2/m^2"
    source: >-
      assumption: aerodynamic drag 0.5 rho Cd A with rho = 1.225 kg/m^3, front area 8.0 m^2
      (2.4 m x 3.4 m less the under-floor gap, atm7100), Cd = 0.8 for a 35 m blunt-nosed tram
