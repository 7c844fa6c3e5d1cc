# The SoftHand bench of thesis ch. 6.3.3: a KUKA LBR iiwa 7 standing on the table with the
# simplified Pisa/IIT SoftHand on its flange, palm down (a designed scoop is mounted on the palm
# per trial), a box that constrains the objects (25 cm high, the SSG bench's wall lowered) across
# the far side of the table, the SSG bench's drop-off box and camera. The arm stands 20 cm nearer
# the wall than on the SSG bench: a top grasp reaches down from above, its wrist over the wall.
# World frame: table top at z = 0, the arm's base at the origin, x away from the arm.
kind: scoop_design
name: softhand_iiwa_sim
arm:
  model: iiwa7
  base_pose: {xyz_m: [0.0, 0.0, 0.0]}
  home_q_rad: [0.0, 0.045, 0.0, -1.893, 0.0, 1.162, 0.0]   # the palm level 45 cm above the table, out of the camera's crop
gripper: {}                      # the simplified Pisa/IIT SoftHand (planners/grippers/soft_hand.py)
depth_camera:                     # a RealSense-D435-like camera on a post beside the table
  eye_m: [0.45, -0.50, 0.70]
  target_m: [0.60, 0.0, 0.0]
  width_px: 320
  height_px: 240
  hfov_rad: 1.2
  far_m: 2.0
  depth_noise_m: 0.001
furniture:
  - {name: wall, pose: {xyz_m: [0.76, 0.0, 0.125]}, size_m: [0.04, 0.80, 0.25], rgba: [0.7, 0.75, 0.8, 1]}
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

