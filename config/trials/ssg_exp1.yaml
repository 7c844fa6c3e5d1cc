# Thesis ch. 3.3.1, Experiment 1: each of the eleven Table 3.3 objects lying free on the table,
# grasped with the scoop sliding on the table; ten trials each (a seeded pose per trial: a few
# cm of position jitter and yaws spread over a half turn). Run:
#   scoopcell trials config/trials/ssg_exp1.yaml [--trials-per-condition N] [--json]
kind: scoop_grasp
experiment: 1
cell: ../cells/ssg_iiwa.yaml
seed: 3301
trials_per_condition: 10
objects_file: ../objects/table_3_3.yaml
objects: [banana, apple, toy_dolphin, spring_clamp, pasta_pack, metal_mug, metal_bowl, gelatin_box,
          screwdriver, chips_can, plastic_funnel]
conditions:
  - {name: table, placement: free, plane: table}
objective: f_o2
xy_jitter_m: 0.02
object_friction: 0.5
