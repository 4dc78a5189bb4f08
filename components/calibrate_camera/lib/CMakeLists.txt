vigor_add_library(vigor_calibrate_camera
  SOURCES src/chessboard_calibration.cpp
  PUBLIC_DEPS vigor_geometry ${OpenCV_LIBS})
