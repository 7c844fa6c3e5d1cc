# Thesis ch. 3.3.2, Experiment 2: each Table 3.3 object against the wall (one side on the wall,
# one on the table), grasped by sliding the scoop down the wall and, as a second condition, along
# the table toward the wall. The thesis ran 3 to 18 trials per object (one per distinct
# orientation, 99 per condition in all); here nine seeded orientations per object and condition
# (99 each). Run:  scoopcell trials config/trials/ssg_exp2.yaml [--trials-per-condition N] [--json]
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
