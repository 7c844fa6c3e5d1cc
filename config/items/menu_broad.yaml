# A broad menu of common tray foods the cell was not tuned on (issue 15): spheres 15-40 mm,
# cubes and bricks 15-35 mm tall, bars up to 100 mm, slices 3-10 mm thick, soft items that
# damage at 4-8 N, sticky and rolling ones. Masses follow from the size and the food's density
# (fruit and vegetables 0.95-1.08 g/cm^3, fried and baked food 0.9, cheese 1.1); friction and
# compliance are estimates in the ranges of food.yaml. Colours are the foods' own.
#   scoopcell trials config/trials/competition.yaml --items config/items/menu_broad.yaml
items:
  blueberry:                   # the smallest sphere: 15 mm
    shape: sphere
    radius_m: 0.0075
    mass_kg: 0.0019
    lateral_friction: 0.5
    rolling_friction: 0.0008     # firm and round: it rolls
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 6000.0, contact_damping_n_s_m: 20.0, damage_force_n: 6.0}
    colour_rgb: [60, 60, 140]
    source: "blueberry, 12-16 mm, ~1.5-2 g"
  cherry_tomato:               # rolls, and bursts
    shape: sphere
    radius_m: 0.0125
    mass_kg: 0.0082
    lateral_friction: 0.4
    rolling_friction: 0.0006
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 5000.0, contact_damping_n_s_m: 20.0, damage_force_n: 8.0}
    colour_rgb: [200, 40, 30]
    source: "cherry tomato, 25 mm, ~8 g"
  grape:
    shape: sphere
    radius_m: 0.011
    mass_kg: 0.006
    lateral_friction: 0.35       # waxy skin
    rolling_friction: 0.0008
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 6000.0, contact_damping_n_s_m: 20.0, damage_force_n: 7.0}
    colour_rgb: [110, 40, 90]
    source: "red grape, 20-24 mm, ~6 g"
  falafel:
    shape: sphere
    radius_m: 0.018
    mass_kg: 0.022
    lateral_friction: 0.8        # fried crust
    rolling_friction: 0.003
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 8000.0, contact_damping_n_s_m: 30.0, damage_force_n: 12.0}
    colour_rgb: [140, 90, 40]
    source: "falafel ball, 35 mm, ~22 g"
  arancino:                    # the largest sphere: 40 mm
    shape: sphere
    radius_m: 0.020
    mass_kg: 0.034
    lateral_friction: 0.8
    rolling_friction: 0.003
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 8000.0, contact_damping_n_s_m: 30.0, damage_force_n: 14.0}
    colour_rgb: [210, 140, 50]
    source: "small arancino, 40 mm, ~34 g"
  dumpling:                    # soft and sticky
    shape: sphere
    radius_m: 0.017
    mass_kg: 0.021
    lateral_friction: 1.1
    rolling_friction: 0.005
    spinning_friction: 0.001
    compliance: {contact_stiffness_n_m: 2000.0, contact_damping_n_s_m: 20.0, damage_force_n: 6.0}
    colour_rgb: [225, 190, 130]
    source: "steamed dumpling, 34 mm, ~21 g"
  cheese_cube:                 # the smallest cube: 15 mm
    shape: box
    size_m: [0.015, 0.015, 0.015]
    mass_kg: 0.0037
    lateral_friction: 0.6
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 15000.0, contact_damping_n_s_m: 40.0, damage_force_n: 15.0}
    colour_rgb: [240, 200, 60]
    source: "cheddar cube, 15 mm, ~3.7 g"
  tofu_cube:                   # soft: damages at 5 N
    shape: box
    size_m: [0.022, 0.022, 0.022]
    mass_kg: 0.0106
    lateral_friction: 0.7
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 2500.0, contact_damping_n_s_m: 20.0, damage_force_n: 5.0}
    colour_rgb: [235, 210, 140]
    source: "fried tofu cube, 22 mm, ~10 g"
  brownie:                     # a brick 25 mm tall, 40 mm square
    shape: box
    size_m: [0.040, 0.040, 0.025]
    mass_kg: 0.036
    lateral_friction: 0.7
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 10000.0, contact_damping_n_s_m: 30.0, damage_force_n: 10.0}
    colour_rgb: [90, 55, 30]
    source: "brownie bite, 40 x 40 x 25 mm, ~36 g"
  fish_finger:                 # a bar 80 mm long
    shape: box
    size_m: [0.080, 0.025, 0.015]
    mass_kg: 0.027
    lateral_friction: 0.8
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 10000.0, contact_damping_n_s_m: 30.0, damage_force_n: 12.0}
    colour_rgb: [210, 160, 70]
    source: "fish finger, 80 x 25 x 15 mm, ~27 g"
  celery_stick:                # the longest bar: 100 mm
    shape: box
    size_m: [0.100, 0.012, 0.010]
    mass_kg: 0.0114
    lateral_friction: 0.9        # moist
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 20000.0, contact_damping_n_s_m: 40.0, damage_force_n: 25.0}
    colour_rgb: [120, 180, 80]
    source: "celery stick, 100 x 12 x 10 mm, ~11 g"
  gnocchi:                     # a short soft roll, sticky
    shape: cylinder
    radius_m: 0.008
    length_m: 0.022
    mass_kg: 0.0046
    lateral_friction: 1.0
    rolling_friction: 0.004
    spinning_friction: 0.001
    compliance: {contact_stiffness_n_m: 2000.0, contact_damping_n_s_m: 20.0, damage_force_n: 4.0}
    colour_rgb: [230, 195, 120]
    source: "potato gnocchi, 22 x 16 mm, ~4.6 g"
  cucumber_slice:              # a 5 mm slice
    shape: disc
    radius_m: 0.018
    thickness_m: 0.005
    edge_radius_m: 0.001
    mass_kg: 0.0048
    lateral_friction: 0.9        # wet
    rolling_friction: 0.0005
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 10000.0, contact_damping_n_s_m: 30.0, damage_force_n: 10.0}
    colour_rgb: [100, 160, 60]
    source: "cucumber slice, 36 x 5 mm, ~5 g"
  pepperoni_slice:             # the thinnest slice: 3 mm
    shape: disc
    radius_m: 0.020
    thickness_m: 0.003
    edge_radius_m: 0.0005
    mass_kg: 0.0038
    lateral_friction: 0.8        # greasy but tacky
    rolling_friction: 0.0005
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 15000.0, contact_damping_n_s_m: 40.0, damage_force_n: 15.0}
    colour_rgb: [170, 50, 40]
    source: "pepperoni slice, 40 x 3 mm, ~4 g"
