# The simulated fixed-stereo cell of paper §3 on one machine: the VME-side controller simulator,
# the robot gateway (taking base-frame screws), the stereo rig simulator, the control-patch
# tracker and the image-based servo.
#   vigor launch deploy/cell-fixed-stereo.yaml          (then drive it with `vigor op`)
# Needs VIGOR_RUN_DIR (where the taught image goal is kept), e.g. VIGOR_RUN_DIR=/tmp/cell.
# What the servo and the tracker believe about the cameras is VIGOR_RIG_CALIBRATION (default: the
# committed calibration of the default rig, made by `vigor calibrate-rig`; docs/fixed-stereo.md).
name: fixed-stereo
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
           --set, move.speed_fraction=0.05]
  - name: stereo_sim
    command: stereo_sim
    restart: on-failure
    args: [--config, "${LAUNCH_DIR}/config/fixed-stereo-cell.yaml",
           --set, "model_file=${LAUNCH_DIR}/models/hull_block.obj",
           --set, "targets_file=${LAUNCH_DIR}/models/workpiece_targets.yaml",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, rate_hz=25, --set, latency_ms=20]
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
           --set, "goal.file=${VIGOR_RUN_DIR}/ibvs_goal.yaml"]
