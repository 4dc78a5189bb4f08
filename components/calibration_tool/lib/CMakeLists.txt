vigor_add_library(vigor_calibration_tool
  SOURCES src/chessboard_calibration.cpp
  PUBLIC_DEPS vigor_geometry ${OpenCV_LIBS})
