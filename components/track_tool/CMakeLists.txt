# `vigor track` (run as vigor_track): the edge tracker offline over a folder of images, for
# diagnosis and tuning. A core library (pose argument, image folder, CSV, overlay) and a thin CLI.
vigor_add_library(vigor_track_tool
  SOURCES lib/src/pose_argument.cpp lib/src/image_folder.cpp lib/src/pose_csv.cpp lib/src/overlay.cpp
  PUBLIC_DEPS vigor_edge_tracker vigor_geometry Eigen3::Eigen ${OpenCV_LIBS})
vigor_add_executable(vigor_track
  SOURCES main.cpp
  DEPS vigor_track_tool vigor_edge_tracker vigor_scene vigor_runtime_parameters CLI11::CLI11
       spdlog::spdlog)
