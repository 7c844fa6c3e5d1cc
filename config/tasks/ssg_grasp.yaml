# The Soft ScoopGripper scoop grasp (thesis ch. 3) as a served task: `scoopcell serve` of this
# file takes orders of grasps on cmd/start, each line an object and the plane to slide on:
#   {"order": [{"object": "metal_bowl", "plane": "table"}]}
# (or `scoopcell ctl start config/orders/ssg_bowl.yaml`); each is scooped and carried to the
# bench's drop-off. The devices are the bench's: `scoopcell sim config/cells/ssg_iiwa.yaml
# --object metal_bowl` in simulation, or the real drivers.
kind: scoop_grasp
cell: ../cells/ssg_iiwa.yaml
runs_dir: runs
seed: 0                 # the GA's and the segmentation's seed
objective: f_o2         # f_o1 = GII, f_o2 = GII + A_scoop/A_tot (thesis Eq. 3.2)
time_limit_s: 600       # cell time for a whole order; past it the order is aborted
