# The scripted first job: scoop one meatball from the table bin and put it on the plate.
task: scripted_pick_place
cell: ../cells/dsg_ur5.yaml
items: ../items/food.yaml
seed: 1
item: meatball
source: bin_table
target: plate
runs_dir: runs
