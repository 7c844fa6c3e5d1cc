# Fifty objects of the YCB set (Calli et al., "The YCB object and model set", 2015) as
# primitives with the set's published sizes (size_mm) and masses: the objects of the thesis's
# ch. 6 and ch. 7 campaigns (50 YCB objects; it does not list which). No YCB mesh is shipped or
# downloaded: each object is the primitive nearest its shape (a bottle a box of its extents, a
# fruit a sphere or ellipsoid, a can a cylinder, a tool a thin box or cylinder lying down), which
# is what a top grasp with the scoop meets first. Hollow objects (mug, bowl, cups) are their
# outsides. Frames and shapes: planners/objects.py.
objects:
  # food: boxes, cans, fruit
  - {name: chips_can, shape: cylinder, radius_m: 0.0375, length_m: 0.250, mass_kg: 0.205, rgba: [0.9, 0.2, 0.1, 1]}
  - {name: master_chef_can, shape: cylinder, radius_m: 0.051, length_m: 0.139, mass_kg: 0.414, rgba: [0.2, 0.3, 0.7, 1]}
  - {name: cracker_box, shape: box, size_m: [0.060, 0.158, 0.210], mass_kg: 0.411, rgba: [0.85, 0.2, 0.1, 1]}
  - {name: sugar_box, shape: box, size_m: [0.038, 0.089, 0.175], mass_kg: 0.514, rgba: [0.95, 0.9, 0.3, 1]}
  - {name: tomato_soup_can, shape: cylinder, radius_m: 0.033, length_m: 0.101, mass_kg: 0.349, rgba: [0.8, 0.1, 0.1, 1]}
  - {name: mustard_bottle, shape: box, size_m: [0.050, 0.085, 0.175], mass_kg: 0.603, rgba: [0.95, 0.85, 0.1, 1]}
  - {name: tuna_fish_can, shape: cylinder, radius_m: 0.0425, length_m: 0.033, mass_kg: 0.171, rgba: [0.3, 0.4, 0.8, 1]}
  - {name: pudding_box, shape: box, size_m: [0.035, 0.110, 0.089], mass_kg: 0.187, rgba: [0.6, 0.35, 0.2, 1]}
  - {name: gelatin_box, shape: box, size_m: [0.028, 0.085, 0.073], mass_kg: 0.097, rgba: [0.8, 0.2, 0.5, 1]}
  - {name: potted_meat_can, shape: box, size_m: [0.050, 0.097, 0.082], mass_kg: 0.370, rgba: [0.3, 0.4, 0.8, 1]}
  - {name: banana, shape: capsule, radius_m: 0.018, length_m: 0.190, axis: x, mass_kg: 0.066, size_mm: [36, 190], rgba: [0.95, 0.85, 0.2, 1]}
  - {name: strawberry, shape: ellipsoid, radii_m: [0.022, 0.022, 0.0275], mass_kg: 0.018, size_mm: [43.8, 55], rgba: [0.9, 0.1, 0.2, 1]}
  - {name: apple, shape: sphere, radius_m: 0.0375, mass_kg: 0.068, size_mm: [75], rgba: [0.8, 0.1, 0.1, 1]}
  - {name: lemon, shape: ellipsoid, radii_m: [0.034, 0.027, 0.027], mass_kg: 0.029, size_mm: [54, 68], rgba: [0.95, 0.9, 0.2, 1]}
  - {name: peach, shape: sphere, radius_m: 0.0295, mass_kg: 0.033, size_mm: [59], rgba: [0.95, 0.6, 0.3, 1]}
  - {name: pear, shape: ellipsoid, radii_m: [0.033, 0.033, 0.050], mass_kg: 0.049, size_mm: [66, 100], rgba: [0.7, 0.8, 0.2, 1]}
  - {name: orange, shape: sphere, radius_m: 0.0365, mass_kg: 0.047, size_mm: [73], rgba: [0.95, 0.5, 0.1, 1]}
  - {name: plum, shape: sphere, radius_m: 0.026, mass_kg: 0.025, size_mm: [52], rgba: [0.5, 0.1, 0.4, 1]}
  # kitchen
  - {name: pitcher_base, shape: cylinder, radius_m: 0.054, length_m: 0.235, mass_kg: 0.178, rgba: [0.3, 0.5, 0.9, 1]}
  - {name: bleach_cleanser, shape: box, size_m: [0.065, 0.098, 0.250], mass_kg: 1.131, rgba: [0.95, 0.95, 0.95, 1]}
  - {name: windex_bottle, shape: box, size_m: [0.080, 0.105, 0.270], mass_kg: 1.022, rgba: [0.3, 0.6, 0.95, 1]}
  - {name: bowl, shape: frustum, bottom_radius_m: 0.040, top_radius_m: 0.0795, height_m: 0.053, mass_kg: 0.147, size_mm: [159, 53], rgba: [0.8, 0.2, 0.2, 1]}
  - {name: mug, shape: cylinder, radius_m: 0.040, length_m: 0.082, mass_kg: 0.118, size_mm: [80, 82], rgba: [0.8, 0.2, 0.2, 1]}
  - {name: sponge, shape: box, size_m: [0.072, 0.114, 0.014], mass_kg: 0.0062, rgba: [0.9, 0.8, 0.2, 1]}
  - {name: plate, shape: cylinder, radius_m: 0.129, length_m: 0.024, mass_kg: 0.279, size_mm: [258, 24], rgba: [0.8, 0.2, 0.2, 1]}
  - {name: fork, shape: box, size_m: [0.198, 0.020, 0.014], mass_kg: 0.034, rgba: [0.8, 0.2, 0.2, 1]}
  - {name: spoon, shape: box, size_m: [0.195, 0.020, 0.014], mass_kg: 0.030, rgba: [0.8, 0.2, 0.2, 1]}
  - {name: knife, shape: box, size_m: [0.215, 0.020, 0.014], mass_kg: 0.031, rgba: [0.8, 0.2, 0.2, 1]}
  - {name: spatula, shape: box, size_m: [0.350, 0.083, 0.035], mass_kg: 0.0515, rgba: [0.2, 0.2, 0.2, 1]}
  - {name: a_cups, shape: frustum, bottom_radius_m: 0.0225, top_radius_m: 0.0275, height_m: 0.060, mass_kg: 0.013, size_mm: [55, 60], rgba: [0.9, 0.3, 0.3, 1]}
  - {name: e_cups, shape: frustum, bottom_radius_m: 0.030, top_radius_m: 0.035, height_m: 0.070, mass_kg: 0.019, size_mm: [70, 70], rgba: [0.3, 0.3, 0.9, 1]}
  # tools
  - {name: power_drill, shape: box, size_m: [0.184, 0.046, 0.186], mass_kg: 0.895, rgba: [0.9, 0.2, 0.1, 1]}
  - {name: wood_block, shape: box, size_m: [0.085, 0.085, 0.200], mass_kg: 0.729, rgba: [0.8, 0.65, 0.4, 1]}
  - {name: scissors, shape: box, size_m: [0.200, 0.087, 0.014], mass_kg: 0.082, rgba: [0.2, 0.4, 0.9, 1]}
  - {name: padlock, shape: box, size_m: [0.047, 0.024, 0.065], mass_kg: 0.208, rgba: [0.7, 0.6, 0.3, 1]}
  - {name: large_marker, shape: cylinder, radius_m: 0.009, length_m: 0.121, axis: x, mass_kg: 0.0158, size_mm: [18, 121], rgba: [0.1, 0.1, 0.1, 1]}
  - {name: adjustable_wrench, shape: box, size_m: [0.205, 0.055, 0.005], mass_kg: 0.252, rgba: [0.7, 0.7, 0.75, 1]}
  - {name: phillips_screwdriver, shape: cylinder, radius_m: 0.0155, length_m: 0.215, axis: x, sections: 16, mass_kg: 0.097, size_mm: [31, 215], rgba: [0.1, 0.6, 0.2, 1]}
  - {name: flat_screwdriver, shape: cylinder, radius_m: 0.0155, length_m: 0.215, axis: x, sections: 16, mass_kg: 0.0984, size_mm: [31, 215], rgba: [0.9, 0.8, 0.1, 1]}
  - {name: medium_clamp, shape: box, size_m: [0.090, 0.115, 0.027], mass_kg: 0.059, rgba: [0.9, 0.5, 0.1, 1]}
  - {name: large_clamp, shape: box, size_m: [0.125, 0.165, 0.032], mass_kg: 0.125, rgba: [0.9, 0.5, 0.1, 1]}
  - {name: extra_large_clamp, shape: box, size_m: [0.165, 0.213, 0.037], mass_kg: 0.202, rgba: [0.9, 0.5, 0.1, 1]}
  # shapes and toys
  - {name: mini_soccer_ball, shape: sphere, radius_m: 0.070, mass_kg: 0.123, size_mm: [140], rgba: [0.95, 0.95, 0.95, 1]}
  - {name: softball, shape: sphere, radius_m: 0.048, mass_kg: 0.191, size_mm: [96], rgba: [0.95, 0.95, 0.6, 1]}
  - {name: baseball, shape: sphere, radius_m: 0.0375, mass_kg: 0.148, size_mm: [75], rgba: [0.95, 0.95, 0.95, 1]}
  - {name: tennis_ball, shape: sphere, radius_m: 0.0324, mass_kg: 0.058, size_mm: [64.7], rgba: [0.8, 0.95, 0.2, 1]}
  - {name: racquetball, shape: sphere, radius_m: 0.0277, mass_kg: 0.041, size_mm: [55.3], rgba: [0.2, 0.3, 0.9, 1]}
  - {name: golf_ball, shape: sphere, radius_m: 0.0214, mass_kg: 0.046, size_mm: [42.7], rgba: [0.95, 0.95, 0.95, 1]}
  - {name: foam_brick, shape: box, size_m: [0.075, 0.050, 0.050], mass_kg: 0.028, rgba: [0.9, 0.2, 0.2, 1]}
  - {name: rubiks_cube, shape: box, size_m: [0.057, 0.057, 0.057], mass_kg: 0.0945, rgba: [0.2, 0.7, 0.3, 1]}
