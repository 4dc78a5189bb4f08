vigor_add_gtest(vigor_test_geometry
  SOURCES test_se3.cpp test_camera_model.cpp test_camera_info_yaml.cpp
  DEPS vigor_geometry ${OpenCV_LIBS}
  LABELS unit)
