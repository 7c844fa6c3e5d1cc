# The real bench of thesis ch. 4: the simulated primitives bench's geometry
# (config/cells/ssg_ur5_primitives.yaml) with the drivers that serve it, for recording
# demonstrations by freedrive (`scoopcell demos record --freedrive --cell THIS --object NAME`)
# and for `scoopcell device NAME --config THIS`: the UR5 over RTDE (its controller's address
# here is a placeholder: set yours), the SSG's four Dynamixel XM430s (zero ticks and ticks per
# radian from the hand's calibration) and an Intel RealSense D435 beside the table
# (T_world_camera from an extrinsic calibration; here the simulated camera's pose: at
# (0.45, -0.50, 0.70) m looking at (0.60, 0, 0)).
devices:
  arm: {backend: ur_rtde, host: 192.168.1.10}
  hand:
    backend: dynamixel
    port: /dev/ttyUSB0
    baud_rate: 1000000
    dovetail_r: {id: 1, zero_ticks: 2048, ticks_per_rad: 651.9}
    dovetail_l: {id: 2, zero_ticks: 2048, ticks_per_rad: -651.9}   # mounted mirrored
    fingers: {id: 3, zero_ticks: 3000, ticks_per_rad: -325.9}      # the tendon reels in downward
    scoop: {id: 4, zero_ticks: 3000, ticks_per_rad: -651.9}
  camera:
    backend: realsense
    width_px: 640
    height_px: 480
    fps: 30
    T_world_camera: {xyz_m: [0.45, -0.50, 0.70], rpy_rad: [-2.5008, 0.0, -0.2915]}
kind: scoop_grasp
name: ssg_ur5_primitives_real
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
