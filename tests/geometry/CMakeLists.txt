vigor_add_gtest(vigor_test_geometry
  SOURCES test_se3.cpp test_camera_model.cpp test_camera_info_yaml.cpp test_camera_file_opencv.cpp
  DEPS vigor_geometry vigor_test_support spdlog::spdlog ${OpenCV_LIBS}
  LABELS unit)
