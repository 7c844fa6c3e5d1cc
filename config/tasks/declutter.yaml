# The decluttering task of thesis ch. 5 under the cell controller: `scoopcell serve` this file
# with the simulated cell served by `scoopcell sim config/cells/ssg_iiwa_declutter.yaml --case
# config/declutter/test_cases/test-01-novel.txt`; a supervisor starts an order with
# config/orders/declutter_table.yaml (scoopcell ctl start config/orders/declutter_table.yaml --cell-id declutter1 ...).
kind: declutter
cell: ../cells/ssg_iiwa_declutter.yaml
policy: models/declutter/ssg_grasp_only/model.pt
runs_dir: runs
time_limit_s: 900
