# Synthetic demonstrations for the primitives of thesis ch. 4 (app/primitives/demonstrator.py):
# six simulated users, each attempting every training object of Table 4.1 a few times, from
# directions along the object frame's x and ±y, with a strategy they would try on the box they
# see. Only grasps the physics says held at the drop-off are kept. THESE ARE NOT HUMANS.
kind: primitives
cell: ../cells/ssg_ur5_primitives.yaml        # relative to this file
objects_file: ../objects/primitives_train.yaml
users: 6
attempts_per_user_and_object: 5
directions_deg: [0, 90, -90]
placement_jitter_m: 0.03
fps: 25
seed: 4001
