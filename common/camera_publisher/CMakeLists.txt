# vigor_camera_publisher: how a camera component puts its frames on DDS (camera/<id>/frame, image,
# info and the publishing counters), written once for every camera kind.
vigor_add_library(vigor_camera_publisher SOURCES src/camera_publisher.cpp
  PUBLIC_DEPS vigor_runtime vigor_geometry ${OpenCV_LIBS}
  DEPS vigor_msg_convert spdlog::spdlog)
