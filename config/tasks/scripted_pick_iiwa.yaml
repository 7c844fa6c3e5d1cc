# The scripted first job on the KUKA LBR iiwa 7 cell.
task: scripted_pick_place
cell: ../cells/dsg_iiwa.yaml
items: ../items/food.yaml
seed: 1
item: meatball
source: bin_table
target: plate
runs_dir: runs
