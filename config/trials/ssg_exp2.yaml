# Thesis ch. 3.3.2, Experiment 2, as the thesis ran it: each Table 3.3 object "placed in a
# certain orientation with respect to the environmental constraints, with one side touching
# the wall and one touching the table", 3 trials per distinct orientation, grasped by sliding
# the scoop down the wall and, as a second condition, along the table toward the wall. The
# orientations (app/scoop_grasp/wall_sides.py): each face the object may rest on (a box on
# each of its three; the mug, the bowl and the dolphin only as they rest: keep_upright in the
# objects file), each distinct side of its footprint on the wall, ±3° and ±3 cm along it.
# The Table 3.3 objects get the thesis's counts: 6 banana, 3 apple, 6 dolphin, 18 spring
# clamp, 18 pasta pack, 3 mug, 3 bowl, 18 gelatin box, 6 screwdriver, 9 chips can, 9 funnel:
# 99 per condition. ssg_exp2_any_yaw.yaml is a harder protocol of our own: any yaw, each
# object on its own face only, so a box may touch the wall with a corner and a long object
# with an end. Run:  scoopcell trials config/trials/ssg_exp2.yaml [--json]
kind: scoop_grasp
experiment: 2
cell: ../cells/ssg_iiwa.yaml
seed: 3302
trials_per_orientation: 3
objects_file: ../objects/table_3_3.yaml
objects: [banana, apple, toy_dolphin, spring_clamp, pasta_pack, metal_mug, metal_bowl, gelatin_box,
          screwdriver, chips_can, plastic_funnel]
conditions:
  - {name: wall, placement: side_on_wall, plane: wall}
  - {name: table, placement: side_on_wall, plane: table}
objective: f_o2
xy_jitter_m: 0.03
object_friction: 0.5
