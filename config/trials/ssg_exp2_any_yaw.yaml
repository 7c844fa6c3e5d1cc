# Thesis ch. 3.3.2, Experiment 2 on a harder protocol of our own: each Table 3.3 object on the
# face it rests on (as in Exp. 1), turned to any of nine seeded yaws per condition and pushed
# against the wall, so a box may touch the wall with a corner and a long object with an end
# (the thesis laid a side on the wall: ssg_exp2.yaml); grasped by sliding the scoop down the
# wall and, as a second condition, along the table toward the wall (99 trials each).
# Run:  scoopcell trials config/trials/ssg_exp2_any_yaw.yaml [--trials-per-condition N] [--json]
kind: scoop_grasp
experiment: 2
cell: ../cells/ssg_iiwa.yaml
seed: 3302
trials_per_condition: 9
objects_file: ../objects/table_3_3.yaml
objects: [banana, apple, toy_dolphin, spring_clamp, pasta_pack, metal_mug, metal_bowl, gelatin_box,
          screwdriver, chips_can, plastic_funnel]
conditions:
  - {name: wall, placement: against_wall, plane: wall}
  - {name: table, placement: against_wall, plane: table}
objective: f_o2
xy_jitter_m: 0.03
object_friction: 0.5
