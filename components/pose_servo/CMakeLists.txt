# pose_servo: the eye-in-hand control law of paper §2.4 (library) and its component.
vigor_add_library(vigor_pose_servo SOURCES lib/src/pose_servo_law.cpp lib/src/taught_target.cpp
  lib/src/teach_window.cpp
  PUBLIC_DEPS vigor_geometry vigor_runtime_parameters DEPS yaml-cpp spdlog::spdlog)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  vigor_add_executable(pose_servo SOURCES main.cpp DEPS vigor_pose_servo vigor_msg_convert vigor_runtime)
endif()
