# The eleven objects of thesis Table 3.3 (Experiments 1 and 2 of ch. 3.3) with their listed
# sizes (size_mm, as the table gives them) and masses. All are primitives. The metal bowl is a
# cup (hollow, 2 mm walls): the camera sees into it, and down a wall the fingers go into it
# and press its walls from inside. The mug and the funnel are still their outsides (not tried
# hollow). The funnel lies on its rim (the thesis does not say how it lay; it does not stay up
# on a 25 mm spout).
# keep_upright: set down only as listed (thesis Exp. 2 kept the mug's and the bowl's hollow
# up, and counts the dolphin's orientations on its belly only); the others may also be set
# down on each of their other stable faces (planners/resting_poses.py).
# Every object rolls against a 5 mm lever (rolling_friction_m, the default): the primitives
# would roll far more freely than the real things (an apple has flat spots, a banana is bent).
# Frames and shapes: planners/objects.py.
objects:
  - {name: banana, shape: capsule, radius_m: 0.018, length_m: 0.190, axis: x, mass_kg: 0.066,
     size_mm: [36, 190], rgba: [0.95, 0.85, 0.2, 1]}
  - {name: apple, shape: sphere, radius_m: 0.0375, mass_kg: 0.068, size_mm: [75],
     rgba: [0.8, 0.1, 0.1, 1]}
  - {name: toy_dolphin, shape: ellipsoid, radii_m: [0.040, 0.100, 0.045], mass_kg: 0.084,
     size_mm: [80, 200, 90], rgba: [0.3, 0.5, 0.9, 1], keep_upright: true}
  - {name: spring_clamp, shape: box, size_m: [0.090, 0.115, 0.027], mass_kg: 0.059,
     size_mm: [90, 115, 27], rgba: [0.9, 0.5, 0.1, 1]}
  - {name: pasta_pack, shape: box, size_m: [0.065, 0.114, 0.182], mass_kg: 0.510,
     size_mm: [65, 114, 182], rgba: [0.2, 0.3, 0.8, 1]}
  - {name: metal_mug, shape: cylinder, radius_m: 0.040, length_m: 0.082, mass_kg: 0.118,
     size_mm: [80, 82], rgba: [0.7, 0.7, 0.75, 1], keep_upright: true}
  - {name: metal_bowl, shape: cup, bottom_radius_m: 0.040, top_radius_m: 0.0795, height_m: 0.053,
     wall_m: 0.002, mass_kg: 0.147, size_mm: [159, 53], rgba: [0.75, 0.75, 0.8, 1], keep_upright: true}
  - {name: gelatin_box, shape: box, size_m: [0.028, 0.085, 0.073], mass_kg: 0.097,
     size_mm: [28, 85, 73], rgba: [0.8, 0.2, 0.5, 1]}
  - {name: screwdriver, shape: cylinder, radius_m: 0.0155, length_m: 0.215, axis: x, sections: 16, mass_kg: 0.0984,
     size_mm: [31, 215], rgba: [0.1, 0.6, 0.2, 1]}
  - {name: chips_can, shape: cylinder, radius_m: 0.0375, length_m: 0.250, mass_kg: 0.205,
     size_mm: [75, 250], rgba: [0.9, 0.2, 0.1, 1]}
  - {name: plastic_funnel, shape: frustum, bottom_radius_m: 0.0625, top_radius_m: 0.0125,
     height_m: 0.115, mass_kg: 0.021, size_mm: [125, 115], rgba: [0.2, 0.7, 0.7, 1]}
