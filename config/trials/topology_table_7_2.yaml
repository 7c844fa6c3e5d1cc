# Thesis Table 7.2 (ch. 7.3): 30 top grasps per object with the original and with the optimal
# scoop, on the SSG on a UR5, judged by the support surface 3 s after the grasp. The scoops are
# those `scoopcell design topology config/design/topology_ssg.yaml` wrote into design_dir. Run:
#   scoopcell trials config/trials/topology_table_7_2.yaml [--trials-per-condition N] [--json]
kind: topology
cell: ../cells/ssg_ur5.yaml
objects_file: ../objects/topology_test.yaml
design_dir: runs/design/topology_ssg
trials_per_condition: 30
seed: 7201
object_friction: 0.5
