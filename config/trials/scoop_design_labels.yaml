# Thesis ch. 6.2.5: the scoop-selection CNN's labels. Every scoop — the SSG's own (OS) and those
# `scoopcell design scoops --hand ssg` wrote — grasps each of the ten training objects against the
# wall, by the ch. 3 scoop grasp sliding down the wall, at the same seeded placements; each
# trial's voxel grid of the scene is saved for the CNN. Run, then train:
#   scoopcell trials config/trials/scoop_design_labels.yaml [--trials-per-condition N] [--json]
#   scoopcell design train-select --hand ssg --labels runs/trials/scoop_design_labels
kind: scoop_design
cell: ../cells/ssg_iiwa.yaml
objects_file: ../objects/scoop_design_train.yaml
scoops_file: runs/design/scoops_ssg/scoops.json
selection: every
plane: wall
trials_per_condition: 5
seed: 6201
