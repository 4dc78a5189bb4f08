# The vision PC of the simulated eye-in-hand cell: the simulated camera, the edge tracker and the
# pose servo (on a real cell camera_gige replaces sim_camera: cell-eye-in-hand-gige.yaml).
#   vigor launch --dds-profiles deploy/dds/vision-pc.xml deploy/vision-pc.yaml
# Needs VIGOR_RUN_DIR (where the taught target is kept), e.g. VIGOR_RUN_DIR=/var/lib/vigor.
name: vision-pc
processes:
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
