# Thesis Table 4.4 in simulation: the twelve novel objects of Table 4.3, grasped with the
# primitives `scoopcell primitives fit` learned (both object models), every primitive of the
# class each model predicts, 5 seeded placements each (the same placements for every model and
# primitive). Fit first: scoopcell demos generate config/primitives/demos_synthetic.yaml, then
# scoopcell primitives fit runs/primitives/demos.
kind: primitives
cell: ../cells/ssg_ur5_primitives.yaml
objects_file: ../objects/primitives_test.yaml
models: runs/primitives/models
approaches: [bbox, shape]
trials_per_condition: 5
placement_jitter_m: 0.03
seed: 4401
