# Thesis ch. 7, the data-driven topology optimisation of the SSG's scoop: 600 top grasps (the 50
# YCB-like objects × 12 orientations κπ/6) with the SSG on a UR5, a 7 × 9 normal-force grid on the
# scoop at 10 Hz, a grasp judged by the support surface 3 s after it; then blobs, DTW, K-medoids
# with k by Calinski-Harabasz; then SIMP on the plate (ABS) and its STL; then the loop closed: the
# optimal scoop mounted, the grasps of the eight Table 7.2 objects of this set re-run at the 12
# orientations, re-analysed and optimised again (iteration_1/). Run:
#   scoopcell design topology config/design/topology_ssg.yaml [--workers N] [--json]
kind: topology
cell: ../cells/ssg_ur5.yaml
objects_file: ../objects/ycb_like.yaml
orientations: 12
seed: 7001
object_friction: 0.5
sensing: {grid_rows: 9, grid_cols: 7, sample_hz: 10.0, judge_after_s: 3.0}
analysis: {min_threshold_n: 0.5, upsample: 8, k_candidates: [2, 3, 4, 5]}
simp: {volume_fraction: 0.5, penalty: 3.0, filter_radius_el: 1.5, max_iterations: 150, tolerance: 0.001, element_size_m: 0.002}
loop: {iterations: 1, orientations: 12, objects: [mug, sugar_box, cracker_box, tuna_fish_can, apple, banana,
                                                  mustard_bottle, phillips_screwdriver]}
