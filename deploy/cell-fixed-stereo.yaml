# The simulated fixed-stereo cell of paper §3 on one machine: the VME-side controller simulator,
# the robot gateway (taking base-frame screws), the stereo rig simulator, the control-patch
# tracker, the image-based servo, and the goal transfer through the projective homography
# (§3.3-3.4) whose goal the servo follows and without which the gateway does not arm.
#   vigor launch deploy/cell-fixed-stereo.yaml          (then drive it with `vigor op`)
# Needs VIGOR_RUN_DIR (where the reference and the taught image goal are kept), e.g.
# VIGOR_RUN_DIR=/tmp/cell. For the §4.1 experiment (a registered image position, no goal
# transfer): VIGOR_GOAL_SOURCE=taught VIGOR_ARM_INTERLOCKS=none.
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
           --set, move.speed_fraction=0.05,
           # no arming without a reachable goal, and a stop when it is withdrawn (the workpiece
           # moved); VIGOR_ARM_INTERLOCKS=none for a registered goal (demo-fixed-stereo-registered)
           --set, "arm.interlocks=${VIGOR_ARM_INTERLOCKS:-goal_transfer.goal_ready}"]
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
           --set, "goal.file=${VIGOR_RUN_DIR}/ibvs_goal.yaml",
           # topic: goal_transfer's goal; taught: a registered position (VIGOR_GOAL_SOURCE=taught)
           --set, "goal.source=${VIGOR_GOAL_SOURCE:-topic}"]
  - name: goal_transfer
    command: goal_transfer
    restart: on-failure
    args: [--set, "calibration_file=${LAUNCH_DIR}/config/fixed-stereo-rig-calibration.yaml",
           --set, "patches_file=${LAUNCH_DIR}/models/effector_patches.yaml",
           --set, "targets_file=${LAUNCH_DIR}/models/workpiece_targets.yaml",
           --set, "reference_file=${VIGOR_RUN_DIR}/goal_reference.yaml"]
