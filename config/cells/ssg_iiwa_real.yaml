# The real Soft ScoopGripper bench: the simulated bench's geometry (config/cells/ssg_iiwa.yaml)
# with the drivers that serve it (`scoopcell device NAME --config config/cells/ssg_iiwa_real.yaml`):
# the iiwa's Sunrise application, the SSG's four Dynamixel XM430s (dovetails, finger tendon, scoop
# tendon; zero ticks and ticks per radian from the hand's calibration) and an Intel RealSense
# D435 beside the table (T_world_camera from an extrinsic calibration; here the simulated
# camera's pose: at (0.45, -0.50, 0.70) m looking at (0.60, 0, 0)).
devices:
  arm: {backend: sunrise, host: 172.31.1.147}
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
name: ssg_iiwa_real
cell_id: ssg1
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
  model: iiwa7
  base_pose: {xyz_m: [-0.20, 0.0, 0.0]}
  home_q_rad: [-1.276, 0.56, 1.748, -1.803, -1.089, 0.841, -2.343]   # the hand level 45 cm above the table, out of the camera's crop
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
  - {name: wall, pose: {xyz_m: [0.76, 0.0, 0.15]}, size_m: [0.04, 0.80, 0.30], rgba: [0.7, 0.75, 0.8, 1]}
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
object_area_xy_m: [0.58, 0.0]
table_friction: 1.0          # Bullet multiplies the two bodies' frictions: object-table = the object's own
safety:
  joint_lower_rad: [-2.967, -2.094, -2.967, -2.094, -2.967, -2.094, -3.054]
  joint_upper_rad: [2.967, 2.094, 2.967, 2.094, 2.967, 2.094, 3.054]
  max_joint_speed_rad_s: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  max_joint_acc_rad_s2: [5.0, 5.0, 5.0, 7.0, 8.0, 10.0, 10.0]
  max_joint_jerk_rad_s3: [50.0, 50.0, 50.0, 70.0, 80.0, 100.0, 100.0]
  max_tcp_speed_m_s: 0.5
  workspace_min_m: [-0.2, -0.8, -0.04]   # guarded moves aim 2 cm into the surface they look for
  workspace_max_m: [0.9, 0.8, 1.0]
sim:
  time_step_s: 0.0041666667
  contact_time_step_s: 0.0020833333
  solver_iterations: 30
