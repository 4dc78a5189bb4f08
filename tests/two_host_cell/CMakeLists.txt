# The eye-in-hand cell on two hosts (network namespaces made by the test): issue 16.
vigor_add_executable(vigor_cell_probe SOURCES cell_probe.cpp
  DEPS vigor_runtime CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)

add_library(vigor_two_host_cell STATIC host_probe.cpp two_host_cell.cpp fault_analysis.cpp)
target_compile_options(vigor_two_host_cell PRIVATE ${VIGOR_WARNINGS})
target_include_directories(vigor_two_host_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigor_two_host_cell PUBLIC vigor_two_host_network vigor_runtime_process
  vigor_runtime vigor_test_support nlohmann_json::nlohmann_json spdlog::spdlog)

# Namespaces and launches of their own: one at a time, and never beside another suite's cell.
vigor_add_gtest(test_two_host_cell SOURCES test_two_host_cell.cpp DEPS vigor_two_host_cell
  LABELS integration safety TIMEOUT 900 RUN_SERIAL)
add_dependencies(test_two_host_cell vigor vigor_cell_probe vigor_link_delay robot_sim
  robot_gateway sim_camera edge_tracker pose_servo eye_in_hand_demo vigor_record)

# vigor_experiment two_host_faults --set short=1: the faults CI runs (a few minutes).
vigor_add_gtest(test_two_host_faults SOURCES test_two_host_faults.cpp
  DEPS vigor_two_host_network vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration safety TIMEOUT 900 RUN_SERIAL)
add_dependencies(test_two_host_faults vigor_experiment)

vigor_add_gtest(test_systemd_units SOURCES test_systemd_units.cpp
  DEPS vigor_runtime_process vigor_test_support LABELS unit)
