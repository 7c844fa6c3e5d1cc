# The ten test objects of thesis Table 7.2 (ch. 7.3), in its order. Eight are objects of the
# design campaign (config/objects/ycb_like.yaml, same sizes and masses); the two wooden toys are
# new to it, meshes of our own (examples/make_object_meshes.py; the thesis gives their sizes only
# in a figure, these are of their kind). The thesis had 7 seen and 3 new objects; which three
# were new its text does not say: here it is 8 and 2.
objects:
  - {name: triangular_toy, mesh: meshes/triangular_toy.obj, mass_kg: 0.035, friction: 0.5, rgba: [0.9, 0.7, 0.2, 1]}
  - {name: bridge_toy, mesh: meshes/bridge_toy.obj, mass_kg: 0.06, friction: 0.5, rgba: [0.2, 0.6, 0.9, 1]}
  - {name: mug, shape: cylinder, radius_m: 0.040, length_m: 0.082, mass_kg: 0.118, size_mm: [80, 82], rgba: [0.8, 0.2, 0.2, 1]}
  - {name: sugar_box, shape: box, size_m: [0.038, 0.089, 0.175], mass_kg: 0.514, rgba: [0.95, 0.9, 0.3, 1]}
  - {name: cracker_box, shape: box, size_m: [0.060, 0.158, 0.210], mass_kg: 0.411, rgba: [0.85, 0.2, 0.1, 1]}
  - {name: tuna_fish_can, shape: cylinder, radius_m: 0.0425, length_m: 0.033, mass_kg: 0.171, rgba: [0.3, 0.4, 0.8, 1]}
  - {name: apple, shape: sphere, radius_m: 0.0375, mass_kg: 0.068, size_mm: [75], rgba: [0.8, 0.1, 0.1, 1]}
  - {name: banana, shape: capsule, radius_m: 0.018, length_m: 0.190, axis: x, mass_kg: 0.066, size_mm: [36, 190], rgba: [0.95, 0.85, 0.2, 1]}
  - {name: mustard_bottle, shape: box, size_m: [0.050, 0.085, 0.175], mass_kg: 0.603, rgba: [0.95, 0.85, 0.1, 1]}
  - {name: phillips_screwdriver, shape: cylinder, radius_m: 0.0155, length_m: 0.215, axis: x, sections: 16, mass_kg: 0.097, size_mm: [31, 215], rgba: [0.1, 0.6, 0.2, 1]}
