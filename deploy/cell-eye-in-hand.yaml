# The simulated eye-in-hand cell of paper §2 on one machine: the VME-side controller simulator,
# the robot gateway, the simulated camera, the edge tracker and the pose servo.
#   vigor launch deploy/cell-eye-in-hand.yaml            (then drive it with `vigor op`)
# Needs VIGOR_RUN_DIR (where the taught target is kept), e.g. VIGOR_RUN_DIR=/tmp/cell.
name: eye-in-hand
processes:
  - name: robot_sim
    command: robot_sim
    restart: on-failure   # each process: a crash costs a restart (the gateway comes up disarmed)
    # SCHED_FIFO for the whole process: robot_sim has no DDS threads to compete with its cycle
    realtime_priority: 50
    pass_name: false     # not a DDS component: no --name, no heartbeat
    ready: started
    args: [--config, "${LAUNCH_DIR}/config/eye-in-hand-cell.yaml",   # the world it simulates
           --set, "link.port=${VIGOR_CONTROLLER_PORT:-30010}"]   # watchdog: 5 missed cycles of 4 ms (the default)
  - name: robot_gateway
    command: robot_gateway
    restart: on-failure
    args: [--set, "controller.port=${VIGOR_CONTROLLER_PORT:-30010}",
           # a State 100 ms late means a lost link (default 50 ms; slack for a loaded 2-core PC)
           --set, controller.state_timeout_ms=100,
           # the thread answering the controller's 4 ms cycles runs SCHED_FIFO (default: normal)
           --set, controller.realtime_priority=50,
           # slow operator moves, so that the tracker follows them
           --set, move.speed_fraction=0.01]
  - name: sim_camera
    command: sim_camera
    restart: on-failure
    args: [--config, "${LAUNCH_DIR}/config/eye-in-hand-cell.yaml",   # the same world
           --set, "model_file=${LAUNCH_DIR}/models/ship_part.obj",
           --set, "camera_info_file=${LAUNCH_DIR}/config/eye_camera.yaml",
           --set, camera_id=eye, --set, rate_hz=25, --set, latency_ms=20]
  - name: edge_tracker
    command: edge_tracker
    restart: on-failure
    args: [--set, "model_file=${LAUNCH_DIR}/models/ship_part.obj",
           --set, "camera_info_file=${LAUNCH_DIR}/config/eye_camera.yaml",
           # commissioning: roughly where the part is, 5 mm and 2 degrees off the truth
           --set, "initial_pose=[0.00397627, -0.003, 0.36464, 0.0155833, 3.11631, -0.0389583]",
           # each image's search starts where the robot's joints have carried the camera
           --set, joint_state_topic=robot/joint_state,
           --set, "calibration.camera_from_flange=[0, 0.08, -0.05, 0, 0, 0]"]
  - name: pose_servo
    command: pose_servo
    restart: on-failure
    args: [--set, "target_file=${VIGOR_RUN_DIR}/pose_servo_target.yaml",
           --set, "model_file=${LAUNCH_DIR}/models/ship_part.obj",
           --set, "camera_info_file=${LAUNCH_DIR}/config/eye_camera.yaml",
           --set, "calibration.camera_from_flange=[0, 0.08, -0.05, 0, 0, 0]",
           # 0.35 rad/s moves the part's image by ~11 px a frame at 25 Hz, about the tracker's
           # search range: the tracker predicts it from the joints (edge_tracker above)
           --set, max_angular_rad_s=0.35, --set, max_linear_m_s=0.1,
           --set, gain.near=2, --set, gain.far=4]
