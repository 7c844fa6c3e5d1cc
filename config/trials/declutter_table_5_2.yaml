# The decluttering test of thesis ch. 5.3.3 (Table 5.2): four cluttered test cases, two of
# novel objects and two of training objects (Table 5.1), each run 10 times greedily; a run ends
# when the scene is clear or after 10 failed actions in a row (or 3 actions per object).
# scoopcell declutter eval config/trials/declutter_table_5_2.yaml --policy models/declutter/ssg_grasp_only --json
kind: declutter
objects: ../objects/table_5_1.yaml
test_cases:
  - ../declutter/test_cases/test-01-novel.txt
  - ../declutter/test_cases/test-02-novel.txt
  - ../declutter/test_cases/test-03-train.txt
  - ../declutter/test_cases/test-04-train.txt
runs_per_scene: 10
max_failures_in_row: 10
max_actions_per_object: 3
workers: 2
seed: 0
