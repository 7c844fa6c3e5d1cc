# Training of the ssg push-grasp policy (thesis ch. 5.3.2): scenes of 12 of the 21 training
# objects of Table 5.1 dropped at random poses, a new scene when cleared or after 10 failed
# actions in a row; the learner's constants are the thesis's (ch. 5.2.3) but for the optimiser
# and the trunk (below), as for the grasp-only policy. 2000 transitions took 82 min with two
# workers on this 2-core machine (2026-12-25; an evaluation shared it for about 50 of them).
# scoopcell declutter train config/declutter/train_ssg_push_grasp.yaml --out models/declutter/ssg_push_grasp
kind: declutter
cell: ../cells/ssg_iiwa_declutter.yaml
objects: ../objects/table_5_1.yaml
training_objects: [apple, peach, orange, strawberry, tennis_ball, baseball, dolphin_plush, batman_plush,
  small_cylinder, candy_tube, scotch_tape, spray_can, chips_can, blue_cup, red_cup, metal_mug,
  pudding_box, gelatin_box, spring_clamp, lego_brick, plastic_funnel]
primitives: [push, grasp]
objects_per_scene: 12
max_failures_in_row: 10
transitions: 2000
workers: 2
seed: 0
trunk: wide
replay_per_step: 2
checkpoint_every: 50
learning:
  # Adam at 1e-3 (VPG's weight decay 2e-5), not the thesis's SGD at 1e-4: that rate tunes VPG's
  # ImageNet-trained trunks; ours starts from scratch (see train_ssg_grasp_only.yaml)
  optimizer: adam
  lr: 0.001
  weight_decay: 0.00002
  epsilon_decay_steps: 800
