# The camera publisher against readers in another participant of this process.
vigor_add_gtest(test_camera_publisher SOURCES test_camera_publisher.cpp
  DEPS vigor_camera_publisher vigor_runtime vigor_test_support LABELS integration TIMEOUT 120)
