# `vigor track` (run as vigor-track): the edge tracker offline over a folder of images, for
# diagnosis and tuning. A core library (pose argument, image folder, CSV, overlay) and a thin CLI.
vigor_add_library(vigor_track_core
  SOURCES src/pose_argument.cpp src/image_folder.cpp src/pose_csv.cpp src/overlay.cpp
  PUBLIC_DEPS vigor_edge_tracking vigor_geometry Eigen3::Eigen ${OpenCV_LIBS})
vigor_add_executable(vigor-track
  SOURCES src/main.cpp
  DEPS vigor_track_core vigor_edge_tracking vigor_scene vigor_parameters CLI11::CLI11
       spdlog::spdlog)
