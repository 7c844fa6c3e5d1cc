# The test objects of thesis ch. 6.3 with their published sizes and masses: Table 6.2's three
# (Experiment 1) and Table 6.3's ten (Experiments 2 and 3), as the nearest primitives (the clamp
# a flat box of its extents, the plush an ellipsoid, the mug its outside, the bowl a cup: hollow,
# 2 mm walls, as Table 3.3's metal bowl).
objects:
  # Table 6.2
  - {name: tennis_ball, shape: sphere, radius_m: 0.0325, mass_kg: 0.0594, size_mm: [65], rgba: [0.8, 0.9, 0.2, 1]}
  - {name: body_spray, shape: cylinder, radius_m: 0.0225, length_m: 0.175, mass_kg: 0.034, size_mm: [45, 175], rgba: [0.2, 0.2, 0.3, 1]}
  - {name: white_box, shape: box, size_m: [0.090, 0.175, 0.060], mass_kg: 0.146, rgba: [0.95, 0.95, 0.95, 1]}
  # Table 6.3
  - {name: clamp, shape: box, size_m: [0.085, 0.110, 0.030], mass_kg: 0.059, rgba: [0.9, 0.5, 0.1, 1]}
  - {name: banana, shape: capsule, radius_m: 0.0175, length_m: 0.160, axis: x, mass_kg: 0.066, size_mm: [35, 160], rgba: [0.95, 0.85, 0.2, 1]}
  - {name: bowl, shape: cup, bottom_radius_m: 0.040, top_radius_m: 0.0775, height_m: 0.055, wall_m: 0.002, mass_kg: 0.147, size_mm: [155, 55], rgba: [0.8, 0.2, 0.2, 1]}
  - {name: brown_box, shape: box, size_m: [0.100, 0.145, 0.065], mass_kg: 0.076, rgba: [0.6, 0.4, 0.2, 1]}
  - {name: screwdriver, shape: cylinder, radius_m: 0.0175, length_m: 0.210, axis: x, mass_kg: 0.0984, size_mm: [35, 210], rgba: [0.2, 0.3, 0.8, 1]}
  - {name: metal_mug, shape: cylinder, radius_m: 0.045, length_m: 0.080, mass_kg: 0.118, size_mm: [90, 80], rgba: [0.7, 0.7, 0.75, 1]}
  - {name: dark_box, shape: box, size_m: [0.115, 0.155, 0.0045], mass_kg: 0.028, rgba: [0.15, 0.15, 0.2, 1]}
  - {name: orange, shape: sphere, radius_m: 0.035, mass_kg: 0.050, size_mm: [70], rgba: [0.95, 0.5, 0.1, 1]}
  - {name: spray_can, shape: cylinder, radius_m: 0.025, length_m: 0.160, mass_kg: 0.118, size_mm: [50, 160], rgba: [0.3, 0.6, 0.3, 1]}
  - {name: plush, shape: ellipsoid, radii_m: [0.050, 0.070, 0.065], mass_kg: 0.102, size_mm: [100, 140, 130], rgba: [0.7, 0.4, 0.3, 1]}
