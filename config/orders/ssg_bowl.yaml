# A grasp order for `scoopcell ctl start` against `scoopcell serve config/tasks/ssg_grasp.yaml`.
order:
  - {object: metal_bowl, plane: table}
