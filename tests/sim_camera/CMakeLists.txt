# sim_camera: the cell view library (unit) and the component in its own process (integration).
vigor_add_gtest(test_cell_view SOURCES test_cell_view.cpp
  DEPS vigor_sim_camera vigor_robot_sim vigor_runtime_parameters LABELS unit)

vigor_add_gtest(test_sim_camera_process SOURCES test_sim_camera_process.cpp
  DEPS vigor_sim_camera vigor_msg_convert vigor_runtime vigor_runtime_process vigor_test_support
  LABELS integration TIMEOUT 180)
add_dependencies(test_sim_camera_process sim_camera)
