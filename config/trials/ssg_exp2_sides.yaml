# Thesis ch. 3.3.2, Experiment 2 as the thesis placed the objects: "one side touching the wall
# and one touching the table", a few trials per distinct orientation. Here each object rests as
# its objects file says, turned so that a side of its footprint lies on the wall (its
# minimum-area rectangle's sides; a round one has one such orientation, a box two), the
# orientations in turn over nine trials, ±3° and ±3 cm along the wall each. The thesis also
# stood boxes on their other faces (6 orientations); this file keeps each object's resting
# pose. ssg_exp2.yaml is the harder protocol: any yaw, so a box may touch the wall with a
# corner and a long object with an end.
# Run:  scoopcell trials config/trials/ssg_exp2_sides.yaml [--trials-per-condition N] [--json]
kind: scoop_grasp
experiment: 2
cell: ../cells/ssg_iiwa.yaml
seed: 3302
trials_per_condition: 9
objects_file: ../objects/table_3_3.yaml
objects: [banana, apple, toy_dolphin, spring_clamp, pasta_pack, metal_mug, metal_bowl, gelatin_box,
          screwdriver, chips_can, plastic_funnel]
conditions:
  - {name: wall, placement: side_on_wall, plane: wall}
  - {name: table, placement: side_on_wall, plane: table}
objective: f_o2
xy_jitter_m: 0.03
object_friction: 0.5
