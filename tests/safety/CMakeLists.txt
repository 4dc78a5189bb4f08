# Multi-process safety tests: robot_sim, robot_gateway and pose_servo as real processes, the
# test as one more DDS participant; each safety link tested with the others out of the way.
# Timing is judged on robot_sim's own cycle log; run serially so no other test loads the host.
vigor_add_gtest(vigor_test_safety_links
  SOURCES test_stream_stops.cpp test_refusals.cpp test_interlocks.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_msg_convert vigor_kinematics vigor_controller_link
       vigor_robot_gateway
       vigor_test_support
  LABELS safety integration
  TIMEOUT 240
  RUN_SERIAL)
add_dependencies(vigor_test_safety_links robot_sim robot_gateway pose_servo)
