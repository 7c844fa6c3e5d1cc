# The same cell as dsg_ur5.yaml with a KUKA LBR iiwa 7 (from pybullet_data) instead of the
# UR5 -- the arm is a line of configuration. Joint limits and speeds: the iiwa 7 R800 datasheet.
#
# The simulated food-tray cell of thesis ch. 8 (Fig. 8.1): the arm on a pedestal with the
# Double-Scoop Gripper; a pick area of three containers at three heights (on the table,
# on a low shelf, on a high shelf) and a place area with a plate, a bowl and a glass.
# World frame: table top at z = 0, the robot's pedestal centred at the origin, x to the front.
kind: tray
name: dsg_iiwa_sim
cell_id: cell1
zenoh:                          # how this cell's processes meet (scoopcell sim / device / run)
  mode: peer
  listen: []                    # e.g. ["tcp/127.0.0.1:7447"]; empty: the process's default
  connect: []
  multicast_scouting: false
  lease_ms: 1000                # a vanished device is noticed within about this time
  state_period_s: 0.05          # device state publication period
  frame_period_s: 0.1           # camera frame stream period (frames are rendered/sent only while subscribed)
  call_timeout_s: 5.0           # timeout of a device call that is not a motion
arm:
  model: iiwa7
  base_pose: {xyz_m: [0.0, 0.0, 0.30], rpy_rad: [0.0, 0.0, 0.0]}
  home_q_rad: [0.0, 0.4, 0.0, -1.6, 0.0, 1.142, 0.0]
gripper:
  model: dsg
  pipe_length_m: 0.20          # the rigid PVC pipe of Fig. 8.2
  scoop_width_m: 0.10          # 10 cm x 6 cm = 60 cm^2 per scoop (ch. 8.2.1)
  scoop_depth_m: 0.06
  finger_drop_m: 0.07
  payload_kg: 0.65             # measured payload of the real DSG
  servo: {max_speed_rad_s: 5.76, stall_torque_nm: 2.5}   # Dynamixel MX-28AT at 12 V
camera:
  width_px: 320                # the real ESP32 camera gives 1280 x 1024; a quarter of that keeps the
  height_px: 256               # CPU renderer at ~30 ms a frame and still resolves 0.7 mm per pixel
  hfov_rad: 1.15
furniture:
  - {name: pedestal, pose: {xyz_m: [0.0, 0.0, 0.15]}, size_m: [0.20, 0.20, 0.30], rgba: [0.3, 0.3, 0.3, 1]}
  # Two shelf boards at two heights, side by side. Thesis Fig. 8.1 stacks them, with one pan
  # between the boards; a reachability check (IK + collision over the pan) found no way for the
  # UR5 with the 29 cm DSG to reach a pan under a board top-down, so here nothing roofs a pan.
  - {name: shelf_low, pose: {xyz_m: [0.05, 0.50, 0.13]}, size_m: [0.36, 0.32, 0.02]}
  - {name: shelf_low_side, pose: {xyz_m: [-0.14, 0.50, 0.07]}, size_m: [0.02, 0.32, 0.14]}
  - {name: shelf_high, pose: {xyz_m: [-0.35, 0.40, 0.39]}, size_m: [0.36, 0.32, 0.02]}
  - {name: shelf_high_side, pose: {xyz_m: [-0.54, 0.40, 0.20]}, size_m: [0.02, 0.32, 0.40]}
containers:
  - name: bin_table
    kind: box
    role: source
    pose: {xyz_m: [0.50, -0.20, 0.005]}
    inner_size_m: [0.30, 0.24]       # a GN 1/2 food pan
    wall_height_m: 0.05
    rgba: [0.95, 0.95, 0.95, 1]
  - name: bin_mid_shelf
    kind: box
    role: source
    pose: {xyz_m: [0.05, 0.50, 0.145]}
    inner_size_m: [0.30, 0.24]       # a GN 1/2 food pan
    wall_height_m: 0.05
    rgba: [0.95, 0.95, 0.95, 1]
  - name: bin_top_shelf
    kind: box
    role: source
    pose: {xyz_m: [-0.35, 0.40, 0.405]}
    inner_size_m: [0.30, 0.24]       # a GN 1/2 food pan
    wall_height_m: 0.05
    rgba: [0.95, 0.95, 0.95, 1]
  - name: plate                # a 26 cm dinner plate, flat 20 cm floor
    kind: plate
    role: target
    pose: {xyz_m: [0.50, 0.15, 0.004]}
    inner_diameter_m: 0.20
    top_diameter_m: 0.26
    wall_height_m: 0.02
  - name: bowl                 # a 15 cm cereal bowl
    kind: bowl
    role: target
    pose: {xyz_m: [0.35, -0.50, 0.004]}
    inner_diameter_m: 0.08
    top_diameter_m: 0.15
    wall_height_m: 0.06
  - name: glass                # a tumbler, 7.5 cm at the rim
    kind: glass
    role: target
    pose: {xyz_m: [0.62, -0.45, 0.004]}
    inner_diameter_m: 0.065
    top_diameter_m: 0.075
    wall_height_m: 0.10
    rgba: [0.8, 0.9, 1.0, 0.5]
safety:
  joint_lower_rad: [-2.967, -2.094, -2.967, -2.094, -2.967, -2.094, -3.054]
  joint_upper_rad: [2.967, 2.094, 2.967, 2.094, 2.967, 2.094, 3.054]
  max_joint_speed_rad_s: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  max_joint_acc_rad_s2: [5.0, 5.0, 5.0, 7.0, 8.0, 10.0, 10.0]
  max_joint_jerk_rad_s3: [50.0, 50.0, 50.0, 70.0, 80.0, 100.0, 100.0]
  max_tcp_speed_m_s: 0.5
  workspace_min_m: [-0.6, -0.8, -0.005]
  workspace_max_m: [0.9, 0.9, 1.2]
sim:
  time_step_s: 0.0041666667          # 1/240 s in free motion
  contact_time_step_s: 0.0020833333  # 1/480 s while the scoops move or a guarded move runs:
                                     # thin plates sliding under flat food need the small step
  solver_iterations: 20
