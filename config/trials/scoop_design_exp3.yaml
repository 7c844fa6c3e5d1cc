# Thesis ch. 6.3.3, Experiment 3 (Fig. 6.9b): the ten novel objects of Table 6.3 against the
# wall, 10 top grasps each by the simplified Pisa/IIT SoftHand with its designed scoop (the one
# of `scoopcell design scoops --hand softhand` whose planned grasp scores best on the scene the
# camera sees) and 10 without it, at the same seeded placements. --json prints
# {"scoop": {"success", "trials"}, "bare": {...}, "per_object": ..., "chosen": ...}.
#   scoopcell design scoops --hand softhand        # -> runs/design/scoops_softhand/scoops.json
#   scoopcell trials config/trials/scoop_design_exp3.yaml [--trials-per-condition N] [--json]
kind: scoop_design
hand: softhand
cell: ../cells/softhand_iiwa.yaml
objects_file: ../objects/scoop_design_test.yaml
objects: [clamp, banana, bowl, brown_box, screwdriver, metal_mug, dark_box, orange, spray_can, plush]
scoops_file: runs/design/scoops_softhand/scoops.json
trials_per_condition: 10
seed: 6303
