# SE(3) maths (paper eqs. 5-6, 12) and the camera of eqs. 1-4 with OpenCV's distortion models.
vigor_add_library(vigor_geometry
  SOURCES
    src/se3.cpp
    src/pose_mean.cpp
    src/distortion.cpp
    src/camera_model.cpp
    src/camera_file.cpp
    src/camera_file_checks.cpp
    src/camera_file_opencv.cpp
    src/camera_info_yaml.cpp
  PUBLIC_DEPS Eigen3::Eigen
  DEPS yaml-cpp opencv_core spdlog::spdlog)
