# Grasps with the learned primitives (thesis ch. 4) as a served task: `scoopcell serve` of this
# file takes orders on cmd/start, each line an object and optionally which of its class's
# primitives to use:
#   {"order": [{"object": "plum"}, {"object": "mouse_box", "primitive": 1}]}
# Each is grasped as the primitive says and carried to the bench's drop-off. The devices are
# the bench's: `scoopcell sim config/cells/ssg_ur5_primitives.yaml --objects
# config/objects/primitives_test.yaml --object plum` in simulation. Fit the models first
# (scoopcell demos generate ..., scoopcell primitives fit ...).
kind: primitives
cell: ../cells/ssg_ur5_primitives.yaml
models: runs/primitives/models
approach: bbox          # bbox: the box's class; shape: the voxel CNN's shape
runs_dir: runs
seed: 0
time_limit_s: 600
