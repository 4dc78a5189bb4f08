# calibrate_camera: chessboard calibration core (lib/) and the vigor_calibrate_camera tool;
# `vigor calibrate-camera` can call the same library.
add_subdirectory(lib)
vigor_add_executable(vigor_calibrate_camera SOURCES main.cpp
  DEPS vigor_calibration_tool CLI11::CLI11)
