# calibrate_camera: chessboard calibration core (lib/) and the vigor-calibrate-camera tool;
# `vigor calibrate-camera` can call the same library.
add_subdirectory(lib)
vigor_add_executable(vigor-calibrate-camera SOURCES main.cpp
  DEPS vigor_calibrate_camera CLI11::CLI11)
