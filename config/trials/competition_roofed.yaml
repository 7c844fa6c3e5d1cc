# The pick-and-place protocol of thesis Table 8.1: each item under the four pick conditions
# (free n=1, constrained n=1, target n=1, free n=3) and the three place containers with n=1
# and n=3, five trials each. Item poses are drawn from the seed. This is the cell of Fig. 8.1
# with its middle pan under a second shelf board, reached with the pipe tilted in.
kind: tray
cell: ../cells/dsg_ur5_roofed.yaml
items: ../items/food.yaml
seed: 8100
trials_per_condition: 5
items_under_test: [meatball, cookie, carrot, sausage, zucchini]
# The source container of each trial is drawn among these three heights: the table, the low
# shelf under a board, and a high shelf.
sources: [bin_table, bin_mid_shelf, bin_top_shelf]
pick_target: plate                # where the pick trials carry the food
damage_force_scale: 1.0           # an item squeezed beyond scale x its damage_force_n is damaged
score:                            # a competition score beside the counts (rules differ per event)
  points_per_item_placed: 10
  penalty_per_drop: 5
  penalty_per_damaged: 10
  time_limit_per_tray_s: 60.0     # placements after this much cell time in a trial score nothing
