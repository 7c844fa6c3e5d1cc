# The 28 objects of thesis Table 5.1 (ch. 5: decluttering), 21 for training and 7 for testing,
# with the masses and sizes the table lists (Ø × height, or l × w × h, mm). Each is the
# primitive nearest its shape: fruit and balls spheres, plushes ellipsoids, cans and tubes
# cylinders, cups and the funnel hollow cups, the tape a ring, the boxes boxes. The table lists
# "mouse box" twice (27 g and 146 g): the second is mouse_box_large. The test scenes
# (config/declutter/test_cases/) are built from these names.
objects:
  # training objects
  - {name: apple, shape: sphere, radius_m: 0.0375, mass_kg: 0.068, rgba: [0.8, 0.1, 0.1, 1]}
  - {name: peach, shape: sphere, radius_m: 0.032, mass_kg: 0.033, rgba: [0.95, 0.6, 0.3, 1]}
  - {name: orange, shape: sphere, radius_m: 0.0315, mass_kg: 0.047, rgba: [0.95, 0.5, 0.1, 1]}
  - {name: strawberry, shape: ellipsoid, radii_m: [0.022, 0.022, 0.0275], mass_kg: 0.018, rgba: [0.9, 0.1, 0.2, 1]}
  - {name: tennis_ball, shape: sphere, radius_m: 0.0325, mass_kg: 0.058, rgba: [0.8, 0.9, 0.2, 1]}
  - {name: baseball, shape: sphere, radius_m: 0.048, mass_kg: 0.191, rgba: [0.95, 0.95, 0.9, 1]}
  - {name: dolphin_plush, shape: ellipsoid, radii_m: [0.040, 0.100, 0.045], mass_kg: 0.084, friction: 0.9, rgba: [0.4, 0.6, 0.9, 1]}
  - {name: batman_plush, shape: ellipsoid, radii_m: [0.070, 0.035, 0.070], mass_kg: 0.102, friction: 0.9, rgba: [0.15, 0.15, 0.2, 1]}
  - {name: small_cylinder, shape: cylinder, radius_m: 0.020, length_m: 0.130, mass_kg: 0.035, rgba: [0.3, 0.5, 0.9, 1]}
  - {name: candy_tube, shape: cylinder, radius_m: 0.018, length_m: 0.225, mass_kg: 0.012, rgba: [0.9, 0.4, 0.7, 1]}
  - {name: scotch_tape, shape: cup, bottom_radius_m: 0.050, top_radius_m: 0.050, height_m: 0.040, wall_m: 0.012, floor: false, mass_kg: 0.075, rgba: [0.7, 0.7, 0.6, 1]}
  - {name: spray_can, shape: cylinder, radius_m: 0.025, length_m: 0.170, mass_kg: 0.118, rgba: [0.6, 0.6, 0.65, 1]}
  - {name: chips_can, shape: cylinder, radius_m: 0.0375, length_m: 0.250, mass_kg: 0.205, rgba: [0.9, 0.2, 0.1, 1]}
  - {name: blue_cup, shape: cup, bottom_radius_m: 0.035, top_radius_m: 0.045, height_m: 0.074, wall_m: 0.003, mass_kg: 0.031, rgba: [0.2, 0.3, 0.9, 1]}
  - {name: red_cup, shape: cup, bottom_radius_m: 0.029, top_radius_m: 0.0375, height_m: 0.068, wall_m: 0.003, mass_kg: 0.021, rgba: [0.9, 0.15, 0.15, 1]}
  - {name: metal_mug, shape: cup, bottom_radius_m: 0.045, top_radius_m: 0.045, height_m: 0.080, wall_m: 0.003, mass_kg: 0.090, rgba: [0.7, 0.7, 0.75, 1]}
  - {name: pudding_box, shape: box, size_m: [0.035, 0.110, 0.089], mass_kg: 0.187, rgba: [0.6, 0.35, 0.2, 1]}
  - {name: gelatin_box, shape: box, size_m: [0.028, 0.085, 0.073], mass_kg: 0.097, rgba: [0.8, 0.2, 0.5, 1]}
  - {name: spring_clamp, shape: box, size_m: [0.090, 0.115, 0.027], mass_kg: 0.059, rgba: [0.95, 0.5, 0.1, 1]}
  - {name: lego_brick, shape: box, size_m: [0.095, 0.035, 0.040], mass_kg: 0.0025, rgba: [0.1, 0.6, 0.2, 1]}
  - {name: plastic_funnel, shape: cup, bottom_radius_m: 0.060, top_radius_m: 0.020, height_m: 0.130, wall_m: 0.003, floor: false, mass_kg: 0.120, rgba: [0.2, 0.7, 0.7, 1]}
  # test objects
  - {name: banana, shape: capsule, radius_m: 0.0175, length_m: 0.175, axis: x, mass_kg: 0.066, rgba: [0.95, 0.85, 0.2, 1]}
  - {name: tuna_fish_can, shape: cylinder, radius_m: 0.0425, length_m: 0.033, mass_kg: 0.171, rgba: [0.3, 0.4, 0.8, 1]}
  - {name: body_spray, shape: cylinder, radius_m: 0.0225, length_m: 0.175, mass_kg: 0.034, rgba: [0.2, 0.2, 0.25, 1]}
  - {name: green_cup, shape: cup, bottom_radius_m: 0.026, top_radius_m: 0.0325, height_m: 0.064, wall_m: 0.003, mass_kg: 0.017, rgba: [0.2, 0.8, 0.3, 1]}
  - {name: mouse_box, shape: box, size_m: [0.040, 0.070, 0.105], mass_kg: 0.027, rgba: [0.9, 0.9, 0.95, 1]}
  - {name: wooden_block, shape: box, size_m: [0.140, 0.063, 0.043], mass_kg: 0.374, rgba: [0.75, 0.6, 0.4, 1]}
  - {name: mouse_box_large, shape: box, size_m: [0.090, 0.175, 0.060], mass_kg: 0.146, rgba: [0.3, 0.3, 0.35, 1]}
