# The smallest tray order: one meatball from the table's food pan onto the plate.
kind: tray
cell: ../cells/dsg_ur5.yaml
items: ../items/food.yaml
seed: 1
runs_dir: runs
retries: 2
sources:
  bin_table: {item: meatball, count: 1, layout: free}   # clear of the walls: a free pick
order:
  - {item: meatball, count: 1, target: plate}
