# The simulated fixed-stereo cell of cell-fixed-stereo.yaml with the rig behind the real GigE
# Vision stack: two gige_sim (source=rig) serve the rig's left and right cameras as Aravis fake
# cameras on 127.0.0.2 and 127.0.0.3, each rendering its camera from robot/joint_state, and two
# camera_gige capture them and publish camera/left|right/{frame,image,info} as stereo_sim would.
#   vigor launch deploy/cell-fixed-stereo-gige.yaml          (then drive it with `vigor op`)
#   VIGOR_GOAL_SOURCE=taught VIGOR_ARM_INTERLOCKS=none \
#     vigor launch deploy/cell-fixed-stereo-gige.yaml deploy/demo-fixed-stereo-registered.yaml
#   vigor launch deploy/cell-fixed-stereo-gige.yaml deploy/demo-fixed-stereo-gige.yaml
# (the goal through the homography: both gige_sim take OP_SIM_DISPLACE, the workpiece moves in both)
# Needs VIGOR_RUN_DIR (the taught image goal, and the cameras' camera_info that gige_sim writes).
# Needs 127.0.0.2 and 127.0.0.3 on lo, which Linux does not give by default, and their GVCP port
# 3956 free (docs/fixed-stereo.md, "Through GigE Vision": add them, or run in a namespace).
#
# The pair: a GigE camera stamps a frame with its own clock. Both gige_sim expose at the
# multiples of their frame period on this host's system clock (same rate: one grid, as a
# hardware trigger gives) and stamp each frame with that instant; camera_gige's
# capture.timestamp=device takes the stamp as host time (the cameras' clock is ours, as a PTP
# camera's is), so the two frames of one exposure carry equal stamps and pair in ibvs_servo
# (pair.tolerance_ms 1). The default, estimated, would add to each camera its own smallest
# render-and-send delay, a few ms apart between the two.
name: fixed-stereo-gige
processes:
  - name: robot_sim
    command: robot_sim
    restart: on-failure
    realtime_priority: 50
    pass_name: false
    ready: started
    args: [--set, "link.port=${VIGOR_CONTROLLER_PORT:-30010}"]   # no turntable in this cell
  - name: robot_gateway
    command: robot_gateway
    restart: on-failure
    args: [--set, "controller.port=${VIGOR_CONTROLLER_PORT:-30010}",
           --set, controller.state_timeout_ms=100,
           --set, controller.realtime_priority=50,
           # the servo's screw is [V_R Omega_R] of paper §3.2, in the base frame
           --set, screw.frame_id=base,
           --set, move.speed_fraction=0.05,
           # as in cell-fixed-stereo.yaml: no arming without goal_transfer's goal
           --set, "arm.interlocks=${VIGOR_ARM_INTERLOCKS:-goal_transfer.goal_ready}"]
  - name: gige_sim_left
    command: gige_sim
    restart: on-failure
    # heartbeat: WARNING until the first joint state; the camera_info is written before it
    args: [--set, source=rig, --set, rig.camera=left, -i, 127.0.0.2, -s, VIGOR-LEFT,
           --frame-rate, "25",   # both cameras at one rate: one exposure grid
           --config, "${LAUNCH_DIR}/config/fixed-stereo-cell.yaml",   # the world stereo_sim reads
           --set, "model_file=${LAUNCH_DIR}/models/ship_part.obj",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, "camera_info_out=${VIGOR_RUN_DIR}/left_camera_info.yaml"]
  - name: gige_sim_right
    command: gige_sim
    restart: on-failure
    args: [--set, source=rig, --set, rig.camera=right, -i, 127.0.0.3, -s, VIGOR-RIGHT,
           --frame-rate, "25",
           --config, "${LAUNCH_DIR}/config/fixed-stereo-cell.yaml",
           --set, "model_file=${LAUNCH_DIR}/models/ship_part.obj",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, "camera_info_out=${VIGOR_RUN_DIR}/right_camera_info.yaml"]
  - name: camera_left
    command: camera_gige
    restart: on-failure
    args: [--set, device=127.0.0.2,
           # the fake camera does not answer packet-size negotiation (loopback: no MTU limit)
           --set, gev.packet_size=8192,
           --set, capture.timestamp=device,   # see the pair, above
           --set, camera_id=left, --set, frame_id=left,
           # the images' consumers get the rig's camera (the tracker and the servo read the rig
           # calibration instead)
           --set, "camera_info_file=${VIGOR_RUN_DIR}/left_camera_info.yaml"]
  - name: camera_right
    command: camera_gige
    restart: on-failure
    args: [--set, device=127.0.0.3,
           --set, gev.packet_size=8192,
           --set, capture.timestamp=device,
           --set, camera_id=right, --set, frame_id=right,
           --set, "camera_info_file=${VIGOR_RUN_DIR}/right_camera_info.yaml"]
  - name: marker_tracker
    command: marker_tracker
    restart: on-failure
    args: [--set, "calibration_file=${LAUNCH_DIR}/config/fixed-stereo-rig-calibration.yaml",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml"]
  - name: ibvs_servo
    command: ibvs_servo
    restart: on-failure
    args: [--set, "calibration_file=${LAUNCH_DIR}/config/fixed-stereo-rig-calibration.yaml",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, "goal.file=${VIGOR_RUN_DIR}/ibvs_goal.yaml",
           --set, "goal.source=${VIGOR_GOAL_SOURCE:-topic}"]
  - name: goal_transfer
    command: goal_transfer
    restart: on-failure
    args: [--set, "calibration_file=${LAUNCH_DIR}/config/fixed-stereo-rig-calibration.yaml",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, "targets_file=${LAUNCH_DIR}/models/workpiece_targets.yaml",
           --set, "reference_file=${VIGOR_RUN_DIR}/goal_reference.yaml"]
