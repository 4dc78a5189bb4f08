# The simulated cells end to end (separate processes; fixed TCP port, so serial).
vigor_add_gtest(test_eye_in_hand_cell SOURCES test_eye_in_hand_cell.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_eye_in_hand_cell vigor robot_sim robot_gateway sim_camera edge_tracker
  pose_servo eye_in_hand_demo)

# The in-process cell of the eye-in-hand experiments (tests/experiments/cell_loop.hpp) against
# the multi-process cell at the demo's point (issue 4's 20 % rule).
vigor_add_gtest(test_cell_loop_agreement SOURCES test_cell_loop_agreement.cpp
  DEPS vigor_cell_loop vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 400 RUN_SERIAL)
add_dependencies(test_cell_loop_agreement vigor robot_sim robot_gateway sim_camera edge_tracker
  pose_servo eye_in_hand_demo)

# The cell's world model (common/cell).
vigor_add_gtest(test_cell_model SOURCES test_cell_model.cpp
  DEPS vigor_cell vigor_geometry vigor_runtime_parameters vigor_test_support LABELS unit)

# The fixed-stereo cell (paper §3-4.1) end to end, and its patch-loss policy.
vigor_add_gtest(test_fixed_stereo_cell SOURCES test_fixed_stereo_cell.cpp
  DEPS vigor_operator_tool vigor_sim_camera vigor_runtime vigor_runtime_process vigor_test_support
       nlohmann_json::nlohmann_json
  LABELS integration safety TIMEOUT 400 RUN_SERIAL)
add_dependencies(test_fixed_stereo_cell vigor robot_sim robot_gateway stereo_sim marker_tracker
  ibvs_servo fixed_stereo_demo goal_transfer vigor_record vigor_plot)

# The same experiment with the rig behind GigE Vision (cell-fixed-stereo-gige.yaml), in a network
# namespace of the test's own whose lo carries 127.0.0.2 and 127.0.0.3 (root, else skipped).
vigor_add_gtest(test_fixed_stereo_gige_cell SOURCES test_fixed_stereo_gige_cell.cpp
  DEPS vigor_operator_tool vigor_runtime vigor_runtime_process vigor_test_support
       nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 400 RUN_SERIAL)
add_dependencies(test_fixed_stereo_gige_cell vigor robot_sim robot_gateway gige_sim camera_gige
  marker_tracker ibvs_servo fixed_stereo_demo vigor_record)

# The goal through the homography on the GigE Vision cell (demo-fixed-stereo-gige.yaml), in its
# own network namespace (root, else skipped).
vigor_add_gtest(test_fixed_stereo_gige_transfer SOURCES test_fixed_stereo_gige_transfer.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 400 RUN_SERIAL)
add_dependencies(test_fixed_stereo_gige_transfer vigor robot_sim robot_gateway gige_sim
  camera_gige marker_tracker ibvs_servo goal_transfer fixed_stereo_demo vigor_record)
