# calibrate_camera: chessboard calibration core (lib/) and the vigor_calibrate_camera tool;
# `vigor calibrate-camera` can call the same library.
add_subdirectory(lib)
vigor_add_executable(vigor_calibrate_camera SOURCES main.cpp
  DEPS vigor_calibration_tool CLI11::CLI11)
# vigor_calibrate_rig: the fixed stereo rig calibrated from the robot's control patches.
vigor_add_executable(vigor_calibrate_rig SOURCES calibrate_rig_main.cpp
  DEPS vigor_operator_tool vigor_marker_tracker vigor_stereo vigor_msg_convert vigor_kinematics
       vigor_runtime CLI11::CLI11)
