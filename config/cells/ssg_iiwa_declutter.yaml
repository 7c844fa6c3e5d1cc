# The decluttering cell of thesis ch. 5 (Fig. 5.1): a KUKA LBR iiwa 7 with an ATI wrist F/T
# and the Soft ScoopGripper, a 0.3 x 0.3 m workspace on the table, an RGB-D camera on a post
# looking down at it (a Kinect-like view, 3 mm heightmap pixels need ~1.5 mm image pixels),
# and a bin beside the workspace for what is grasped.
# World frame: table top at z = 0, the arm's base at the origin, x away from the arm.
kind: declutter
name: ssg_iiwa_declutter
arm:
  model: iiwa7
  base_pose: {xyz_m: [0.0, 0.0, 0.0]}
  home_q_rad: [-0.927, -0.047, 0.373, -2.014, -0.851, 0.9, -1.663]   # the hand 40 cm up beside the workspace, out of the view
gripper:
  model: ssg
workspace:
  centre_xy_m: [0.55, 0.0]
  size_m: 0.3
  pixels: 100
depth_camera:
  eye_m: [0.55, 0.0, 0.75]
  target_m: [0.55, 0.0, 0.0]
  up: [1.0, 0.0, 0.0]
  width_px: 320
  height_px: 240
  hfov_rad: 0.70
  far_m: 2.0
  depth_noise_m: 0.001
bin:
  name: bin
  kind: box
  role: target
  pose: {xyz_m: [0.50, 0.46, 0.005]}
  inner_size_m: [0.32, 0.30]
  wall_height_m: 0.06
  rgba: [0.3, 0.6, 0.3, 1]
safety:
  joint_lower_rad: [-2.967, -2.094, -2.967, -2.094, -2.967, -2.094, -3.054]
  joint_upper_rad: [2.967, 2.094, 2.967, 2.094, 2.967, 2.094, 3.054]
  max_joint_speed_rad_s: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  max_joint_acc_rad_s2: [5.0, 5.0, 5.0, 7.0, 8.0, 10.0, 10.0]
  max_joint_jerk_rad_s3: [50.0, 50.0, 50.0, 70.0, 80.0, 100.0, 100.0]
  max_tcp_speed_m_s: 0.5
  workspace_min_m: [-0.2, -0.8, -0.04]
  workspace_max_m: [0.9, 0.8, 1.0]
sim:
  time_step_s: 0.0041666667
  contact_time_step_s: 0.0020833333
  solver_iterations: 30
