vigor_add_gtest(test_pose_servo SOURCES test_pose_servo_law.cpp test_taught_target.cpp
  test_teach_window.cpp
  DEPS vigor_pose_servo LABELS unit)
