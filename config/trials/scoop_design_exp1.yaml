# Thesis ch. 6.3.1, Experiment 1 (Table 6.2): each scoop on the three prototypical test objects,
# 10 wall-slide grasps each; compare with `scoopcell design select --hand ssg --object NAME`.
#   scoopcell trials config/trials/scoop_design_exp1.yaml [--trials-per-condition N] [--json]
kind: scoop_design
cell: ../cells/ssg_iiwa.yaml
objects_file: ../objects/scoop_design_test.yaml
objects: [tennis_ball, body_spray, white_box]
scoops_file: runs/design/scoops_ssg/scoops.json
selection: every
compare_cnn: true   # the CNN's estimate beside the measured rates (needs design train-select)
model_dir: runs/design/select_ssg
plane: wall
trials_per_condition: 10
seed: 6301
