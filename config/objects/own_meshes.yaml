# Our own mesh objects (none of them from the thesis), written by examples/make_object_meshes.py:
# a cup (hollow and open: non-convex), a bent banana (a tapered tube along an arc), an L bracket
# and a scanned-like potato (STL in millimetres with holes in its surface, as a scan arrives).
# Mesh paths are relative to this file; the simulation collides them as CoACD's convex pieces.
objects:
  - {name: cup, mesh: meshes/cup.obj, mass_kg: 0.12, friction: 0.6, rgba: [0.9, 0.9, 0.95, 1]}
  - {name: bent_banana, mesh: meshes/bent_banana.obj, mass_kg: 0.12, rgba: [0.95, 0.85, 0.2, 1]}
  - {name: l_bracket, mesh: meshes/l_bracket.obj, mass_kg: 0.09, friction: 0.4, rgba: [0.5, 0.5, 0.55, 1]}
  - {name: scanned_potato, mesh: meshes/scanned_potato.stl, scale: 0.001, mass_kg: 0.1,
     rolling_friction_m: 0.008, rgba: [0.75, 0.6, 0.35, 1]}
