# Messages <-> Eigen/OpenCV, validated, at the edge of every component.
vigor_add_library(vigor_msg_convert SOURCES src/convert.cpp
  PUBLIC_DEPS vigor_runtime vigor_geometry ${OpenCV_LIBS})
