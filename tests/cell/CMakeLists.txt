# The simulated cells end to end (separate processes; fixed TCP port, so serial).
vigor_add_gtest(test_eye_in_hand_cell SOURCES test_eye_in_hand_cell.cpp
  DEPS vigor_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_eye_in_hand_cell vigor robot_sim robot_gateway sim_camera edge_tracker
  pose_servo eye_in_hand_demo)
