# The default simulated tray order (thesis ch. 8): one meatball each on the plate, in the bowl
# and in the glass — the three place strategies (floor, both walls, one wall) — picked from
# the table's food pan, where the first picks are target picks among several meatballs.
kind: tray
cell: ../cells/dsg_ur5.yaml
items: ../items/food.yaml
seed: 1
runs_dir: runs
retries: 2                     # failed picks of an item before it is recorded as not done
sources:                       # what each source container holds at the start
  bin_table: {item: meatball, count: 3}
order:
  - {item: meatball, count: 1, target: plate}
  - {item: meatball, count: 1, target: bowl}
  - {item: meatball, count: 1, target: glass}
