# The twelve novel test objects of thesis Table 4.3 with their listed sizes and masses. The
# shapes are our reading of Fig. 4.9: the mango an ellipsoid, the plush a soft toy (an ellipsoid
# sitting on a seat 15 mm high, 82 x 41 mm: a rigid ellipsoid stood on its end balances on one
# point and falls at the first touch, a stuffed toy settles on its seat),
# the scotch tape a ring (a cup with no floor), the plastic mug a cup, the hollow box an open
# box. shape_class is what the thesis's CNN predicted (Table 4.4), kept to score our CNN.
objects:
  - {name: mango, shape: ellipsoid, radii_m: [0.0375, 0.0475, 0.0325], mass_kg: 0.253, shape_class: sphere, rgba: [0.95, 0.7, 0.2, 1]}
  - {name: plum, shape: sphere, radius_m: 0.025, mass_kg: 0.028, shape_class: sphere, rgba: [0.5, 0.1, 0.4, 1]}
  - {name: plush, shape: ellipsoid, radii_m: [0.070, 0.035, 0.0775], seat_m: 0.015, mass_kg: 0.102, shape_class: sphere, rgba: [0.9, 0.8, 0.6, 1]}
  - {name: cylindrical_box, shape: cylinder, radius_m: 0.065, length_m: 0.250, sections: 32, mass_kg: 0.124, shape_class: cylinder, rgba: [0.3, 0.6, 0.9, 1]}
  - {name: spray_can, shape: cylinder, radius_m: 0.025, length_m: 0.170, mass_kg: 0.118, shape_class: cylinder, rgba: [0.9, 0.9, 0.9, 1]}
  - {name: banana, shape: capsule, radius_m: 0.0175, length_m: 0.175, axis: x, mass_kg: 0.066, shape_class: cylinder, rgba: [0.95, 0.85, 0.2, 1]}
  - {name: scotch_tape, shape: cup, bottom_radius_m: 0.050, top_radius_m: 0.050, height_m: 0.040, wall_m: 0.012, floor: false, mass_kg: 0.075, shape_class: hollow, rgba: [0.7, 0.7, 0.6, 1]}
  - {name: plastic_mug, shape: cup, bottom_radius_m: 0.040, top_radius_m: 0.040, height_m: 0.070, wall_m: 0.003, mass_kg: 0.028, shape_class: hollow, rgba: [0.3, 0.8, 0.3, 1]}
  - {name: hollow_box, shape: open_box, size_m: [0.115, 0.130, 0.105], wall_m: 0.003, mass_kg: 0.021, shape_class: hollow, rgba: [0.8, 0.6, 0.4, 1]}
  - {name: mouse_box, shape: box, size_m: [0.040, 0.070, 0.105], mass_kg: 0.027, shape_class: cuboid, rgba: [0.2, 0.2, 0.8, 1]}
  - {name: metal_box, shape: box, size_m: [0.070, 0.095, 0.070], mass_kg: 0.044, shape_class: cuboid, rgba: [0.7, 0.7, 0.7, 1]}
  - {name: blue_box, shape: box, size_m: [0.075, 0.120, 0.150], mass_kg: 0.091, shape_class: cuboid, rgba: [0.1, 0.3, 0.9, 1]}
