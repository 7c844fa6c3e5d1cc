# The ten training objects of the scoop-selection CNN (thesis ch. 6.2.5, Fig. 6.6): two per
# paradigmatic shape — sphere, cylinder, cuboid, hollow — and a plush toy; the blue cylinder
# twice, standing and lying. The thesis gives no sizes for them: these are common objects of
# those shapes, primitives with their sizes and masses (frames and shapes: planners/objects.py).
objects:
  - {name: foam_ball, shape: sphere, radius_m: 0.035, mass_kg: 0.030, rgba: [0.9, 0.5, 0.1, 1]}
  - {name: lime, shape: sphere, radius_m: 0.026, mass_kg: 0.060, rgba: [0.4, 0.8, 0.2, 1]}
  - {name: blue_cylinder_standing, shape: cylinder, radius_m: 0.030, length_m: 0.150, mass_kg: 0.120, rgba: [0.2, 0.3, 0.9, 1]}
  - {name: blue_cylinder_lying, shape: cylinder, radius_m: 0.030, length_m: 0.150, axis: x, mass_kg: 0.120, rgba: [0.2, 0.3, 0.9, 1]}
  - {name: soda_can, shape: cylinder, radius_m: 0.033, length_m: 0.122, mass_kg: 0.100, rgba: [0.8, 0.1, 0.1, 1]}
  - {name: tea_box, shape: box, size_m: [0.070, 0.120, 0.060], mass_kg: 0.090, rgba: [0.3, 0.6, 0.3, 1]}
  - {name: rice_box, shape: box, size_m: [0.050, 0.090, 0.140], mass_kg: 0.200, rgba: [0.9, 0.9, 0.8, 1]}
  - {name: paper_cup, shape: frustum, bottom_radius_m: 0.026, top_radius_m: 0.040, height_m: 0.090, mass_kg: 0.012, rgba: [0.95, 0.95, 0.95, 1]}
  - {name: small_bowl, shape: frustum, bottom_radius_m: 0.035, top_radius_m: 0.060, height_m: 0.050, mass_kg: 0.090, rgba: [0.2, 0.6, 0.8, 1]}
  - {name: plush_toy, shape: ellipsoid, radii_m: [0.050, 0.040, 0.045], mass_kg: 0.060, rgba: [0.7, 0.4, 0.3, 1]}
