# The bench of thesis ch. 4 (grasp primitives from demonstrations): a UR5 with the Soft
# ScoopGripper on a table, an RGB-D camera overlooking it, a drop-off box. The SSG bench file
# asks for a wall; here it stands beyond the arm's reach (ch. 4 grasps on the open table), and
# the objects are put 50 cm in front of the base, where the arm reaches them from the sides too.
# World frame: table top at z = 0, the arm's base at the origin, x away from the arm.
kind: scoop_grasp
name: ssg_ur5_primitives_sim
cell_id: ssg_ur5_primitives
zenoh:
  mode: peer
  listen: []
  connect: []
  multicast_scouting: false
  lease_ms: 1000
  state_period_s: 0.05
  frame_period_s: 0.2
  call_timeout_s: 5.0
arm:
  model: ur5
  base_pose: {xyz_m: [0.05, 0.0, 0.0]}
  home_q_rad: [-0.645, -2.290, 1.826, -1.782, -1.132, -2.060]   # the hand level 45 cm above the table at x 0.42 m, as the iiwa bench
gripper:
  model: ssg                     # the thesis's SSG: 101 x 70 mm scoop, fingers 85 mm above it
  scoop_length_m: 0.101
  scoop_width_m: 0.070
  palm_height_m: 0.085
  phalanx_lengths_m: [0.045, 0.035, 0.030]
depth_camera:                     # a RealSense-D435-like camera on a post beside the table
  eye_m: [0.45, -0.50, 0.70]
  target_m: [0.60, 0.0, 0.0]
  width_px: 320
  height_px: 240
  hfov_rad: 1.2
  far_m: 2.0
  depth_noise_m: 0.001
furniture:
  - {name: wall, pose: {xyz_m: [1.10, 0.0, 0.15]}, size_m: [0.04, 0.80, 0.30], rgba: [0.7, 0.75, 0.8, 1]}   # out of reach: ch. 4 grasps on the open table
containers:
  - name: dropoff
    kind: box
    role: target
    pose: {xyz_m: [0.35, 0.45, 0.005]}
    inner_size_m: [0.30, 0.30]      # a tote
    wall_height_m: 0.05
    rgba: [0.3, 0.6, 0.3, 1]
dropoff: dropoff
wall: wall
object_area_xy_m: [0.50, 0.0]
table_friction: 1.0          # Bullet multiplies the two bodies' frictions: object-table = the object's own
safety:
  joint_lower_rad: [-3.14159, -3.14159, -3.14159, -6.28318, -6.28318, -6.28318]   # the UR5 wrists turn ±360°
  joint_upper_rad: [3.14159, 3.14159, 3.14159, 6.28318, 6.28318, 6.28318]
  max_joint_speed_rad_s: [2.0, 2.0, 2.5, 3.0, 3.0, 3.0]
  max_joint_acc_rad_s2: [6.0, 6.0, 8.0, 10.0, 10.0, 10.0]
  max_joint_jerk_rad_s3: [60.0, 60.0, 80.0, 100.0, 100.0, 100.0]
  max_tcp_speed_m_s: 0.5
  workspace_min_m: [-0.2, -0.8, -0.04]   # guarded moves aim 2 cm into the surface they look for
  workspace_max_m: [0.9, 0.8, 1.0]
sim:
  time_step_s: 0.0041666667
  contact_time_step_s: 0.0020833333
  solver_iterations: 30
