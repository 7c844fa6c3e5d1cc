# The simulated food-tray cell of thesis ch. 8 (Fig. 8.1) with its middle pan roofed: a UR5 on
# a pedestal with the Double-Scoop Gripper; a pick area of three containers at three heights (on
# the table, on a low shelf under a second board, on a high shelf) and a place area with a
# plate, a bowl and a glass. The cell reaches under the board with the pipe tilted in from the
# open side (the side facing the robot), as the thesis's DSG did.
# World frame: table top at z = 0, the robot's pedestal centred at the origin, x to the front.
kind: tray
name: dsg_ur5_roofed_sim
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
  model: ur5
  base_pose: {xyz_m: [0.0, 0.0, 0.30], rpy_rad: [0.0, 0.0, 0.0]}
  home_q_rad: [0.0, -1.3, 1.3, -1.571, -1.571, 0.0]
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
  # A shelf unit whose low board holds the middle pan, pushed to the boards' front edge, and
  # whose second board roofs it: 28 cm from the pan's floor to the board's underside, the
  # spacing of a kitchen's wall shelves (25-30 cm). The unit stands 53 cm from the robot (the
  # pan's front wall): nearer, the tilted tool's flange comes over the robot's own base.
  - {name: shelf_low, pose: {xyz_m: [0.05, 0.69, 0.13]}, size_m: [0.36, 0.32, 0.02]}
  - {name: shelf_roof, pose: {xyz_m: [0.05, 0.69, 0.435]}, size_m: [0.36, 0.32, 0.02]}
  - {name: shelf_side_left, pose: {xyz_m: [-0.14, 0.69, 0.2225]}, size_m: [0.02, 0.32, 0.445]}
  - {name: shelf_side_right, pose: {xyz_m: [0.24, 0.69, 0.2225]}, size_m: [0.02, 0.32, 0.445]}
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
    pose: {xyz_m: [0.05, 0.65, 0.145]}
    inner_size_m: [0.30, 0.24]       # a GN 1/2 food pan, its front wall under the board's edge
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
  joint_lower_rad: [-3.14159, -3.14159, -3.14159, -6.28318, -6.28318, -6.28318]   # the UR5 wrists turn ±360°
  joint_upper_rad: [3.14159, 3.14159, 3.14159, 6.28318, 6.28318, 6.28318]
  max_joint_speed_rad_s: [2.0, 2.0, 2.5, 3.0, 3.0, 3.0]
  max_joint_acc_rad_s2: [6.0, 6.0, 8.0, 10.0, 10.0, 10.0]
  max_joint_jerk_rad_s3: [60.0, 60.0, 80.0, 100.0, 100.0, 100.0]
  max_tcp_speed_m_s: 0.5
  workspace_min_m: [-0.6, -0.8, -0.005]
  workspace_max_m: [0.9, 0.9, 1.2]
sim:
  time_step_s: 0.0041666667          # 1/240 s in free motion
  contact_time_step_s: 0.0020833333  # 1/480 s while the scoops move or a guarded move runs:
                                     # thin plates sliding under flat food need the small step
  solver_iterations: 10
