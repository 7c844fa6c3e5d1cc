# Thesis ch. 6.3.2, Experiment 2 (Fig. 6.9a): the ten novel objects of Table 6.3 against the
# wall, 10 wall-slide grasps each with the SSG's original scoop and 10 with the scoop the trained
# CNN picks from the scene's voxel grid (per trial). --json prints
# {"optimal": {"success", "trials"}, "original": {...}, "per_object": ...}.
#   scoopcell trials config/trials/scoop_design_exp2.yaml [--trials-per-condition N] [--json]
kind: scoop_design
cell: ../cells/ssg_iiwa.yaml
objects_file: ../objects/scoop_design_test.yaml
objects: [clamp, banana, bowl, brown_box, screwdriver, metal_mug, dark_box, orange, spray_can, plush]
scoops_file: runs/design/scoops_ssg/scoops.json
selection: cnn
model_dir: runs/design/select_ssg
plane: wall
trials_per_condition: 10
seed: 6302
