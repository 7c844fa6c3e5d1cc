# The twelve training objects of thesis Table 4.1 (ch. 4: grasp primitives learned from
# demonstrations), with the sizes the table lists; masses the table does not give are YCB's
# where the object is YCB's, else estimates (marked). Objects the thesis demonstrated in more
# than one pose (the candy tube standing or lying, the brown box on either face) are listed once
# per pose. shape_class is the label of the shape-based model (Table 4.1's last column). The
# hollow ones (mug, funnel, bowl) are hollow: a cup is a hollow frustum open at the top.
objects:
  - {name: strawberry, shape: sphere, radius_m: 0.0175, mass_kg: 0.018, shape_class: sphere, rgba: [0.9, 0.1, 0.2, 1]}
  - {name: peach, shape: sphere, radius_m: 0.032, mass_kg: 0.033, shape_class: sphere, rgba: [0.95, 0.6, 0.3, 1]}
  - {name: apple, shape: sphere, radius_m: 0.038, mass_kg: 0.068, shape_class: sphere, rgba: [0.8, 0.1, 0.1, 1]}
  - {name: small_cylinder, shape: cylinder, radius_m: 0.020, length_m: 0.130, mass_kg: 0.060, shape_class: cylinder, rgba: [0.3, 0.5, 0.9, 1]}   # mass: estimate
  - {name: small_cylinder_lying, shape: cylinder, radius_m: 0.020, length_m: 0.130, axis: x, mass_kg: 0.060, shape_class: cylinder, rgba: [0.3, 0.5, 0.9, 1]}
  - {name: candy_tube, shape: cylinder, radius_m: 0.018, length_m: 0.225, mass_kg: 0.050, shape_class: cylinder, rgba: [0.9, 0.4, 0.7, 1]}   # mass: estimate
  - {name: candy_tube_lying, shape: cylinder, radius_m: 0.018, length_m: 0.225, axis: x, mass_kg: 0.050, shape_class: cylinder, rgba: [0.9, 0.4, 0.7, 1]}
  - {name: chips_can, shape: cylinder, radius_m: 0.033, length_m: 0.230, mass_kg: 0.205, shape_class: cylinder, rgba: [0.9, 0.2, 0.1, 1]}
  - {name: metal_mug, shape: cup, bottom_radius_m: 0.045, top_radius_m: 0.045, height_m: 0.080, wall_m: 0.003, mass_kg: 0.118, shape_class: hollow, rgba: [0.7, 0.7, 0.75, 1]}
  - {name: plastic_funnel, shape: cup, bottom_radius_m: 0.060, top_radius_m: 0.020, height_m: 0.130, wall_m: 0.003, floor: false, mass_kg: 0.021, shape_class: hollow, rgba: [0.2, 0.7, 0.7, 1]}   # on its wide rim, as in ch. 3
  - {name: metal_bowl, shape: cup, bottom_radius_m: 0.045, top_radius_m: 0.080, height_m: 0.050, wall_m: 0.003, mass_kg: 0.147, shape_class: hollow, rgba: [0.75, 0.75, 0.8, 1]}
  - {name: cube, shape: box, size_m: [0.030, 0.030, 0.030], mass_kg: 0.020, shape_class: cuboid, rgba: [0.2, 0.7, 0.3, 1]}   # mass: estimate
  - {name: jelly_box, shape: box, size_m: [0.025, 0.085, 0.070], mass_kg: 0.097, shape_class: cuboid, rgba: [0.8, 0.2, 0.5, 1]}
  - {name: brown_box, shape: box, size_m: [0.052, 0.185, 0.135], mass_kg: 0.150, shape_class: cuboid, rgba: [0.6, 0.45, 0.3, 1]}   # mass: estimate
  - {name: brown_box_flat, shape: box, size_m: [0.135, 0.185, 0.052], mass_kg: 0.150, shape_class: cuboid, rgba: [0.6, 0.45, 0.3, 1]}
