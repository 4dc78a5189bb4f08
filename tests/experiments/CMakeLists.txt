# Tracker experiments of issue 3 (rendered mock-up, ground truth known here only) and the
# multi-process tests of `vigor track`.
add_library(vigor_experiment_scenes STATIC scenes.cpp)
target_compile_options(vigor_experiment_scenes PRIVATE ${VIGOR_WARNINGS})
target_include_directories(vigor_experiment_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigor_experiment_scenes PUBLIC vigor_geometry Eigen3::Eigen)
# source_path() without $VIGOR_SOURCE_DIR: the tree this was built from.
target_compile_definitions(vigor_experiment_scenes PRIVATE
  VIGOR_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ViSP's tracker for tracker_vs_visp, when installed (defines vigor_visp_tracker either way).
add_subdirectory(visp)

# The eye-in-hand cell in one process and in simulated time (cell_loop.hpp), for exp_eye_in_hand
# and tests/cell/test_cell_loop_agreement.
add_library(vigor_cell_loop STATIC cell_config.cpp cell_loop.cpp cell_protocol.cpp
  pose_statistics.cpp)
target_compile_options(vigor_cell_loop PRIVATE ${VIGOR_WARNINGS})
target_include_directories(vigor_cell_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigor_cell_loop PUBLIC vigor_robot_sim vigor_robot_gateway vigor_sim_camera
  vigor_edge_tracker vigor_pose_servo nlohmann_json::nlohmann_json PRIVATE vigor_launch
  vigor_geometry)

# Every exp_*.cpp registers its experiments itself (experiment_registry.hpp).
file(GLOB experiment_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exp_*.cpp)
vigor_add_executable(vigor_experiment
  SOURCES experiment_main.cpp fixed_stereo_world.cpp visp_data.cpp tracker_runs.cpp
          ${experiment_sources}
  DEPS vigor_experiment_scenes vigor_edge_tracker vigor_scene vigor_geometry CLI11::CLI11
       nlohmann_json::nlohmann_json spdlog::spdlog ${OpenCV_LIBS} vigor_visp_tracker)

# Renders a short sequence into a folder and runs build/bin/vigor_track on it as a process.
vigor_add_gtest(vigor_test_track_cli
  SOURCES test_track_cli.cpp
  DEPS vigor_experiment_scenes vigor_scene vigor_geometry vigor_runtime_process vigor_test_support
       ${OpenCV_LIBS}
  LABELS integration TIMEOUT 300)
add_dependencies(vigor_test_track_cli vigor_track)

# Smoke run of the sequence experiment: correctness only (no timing).
vigor_add_gtest(vigor_test_experiment_smoke
  SOURCES test_experiment_smoke.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
add_dependencies(vigor_test_experiment_smoke vigor_experiment)

# stop_latency runs the robot side as processes (tests/support's RobotCell).
target_link_libraries(vigor_experiment PRIVATE vigor_runtime vigor_runtime_process vigor_msg_convert
  vigor_controller_link vigor_test_support)
add_dependencies(vigor_experiment robot_sim robot_gateway pose_servo)
# crash_recovery launches the whole eye-in-hand cell with `vigor launch`.
add_dependencies(vigor_experiment vigor sim_camera edge_tracker)

# eye_in_hand_repeatability and eye_in_hand_turntable (exp_eye_in_hand.cpp).
target_link_libraries(vigor_experiment PRIVATE vigor_cell_loop)
# two_host_faults runs the cell on two hosts (network namespaces, tests/two_host_cell).
target_link_libraries(vigor_experiment PRIVATE vigor_two_host_cell)
add_dependencies(vigor_experiment vigor_cell_probe vigor_link_delay)
vigor_add_gtest(vigor_test_pose_statistics SOURCES test_pose_statistics.cpp
  DEPS vigor_cell_loop LABELS unit)
vigor_add_gtest(vigor_test_cell_loop SOURCES test_cell_loop.cpp DEPS vigor_cell_loop
  LABELS integration TIMEOUT 120)

# crash_recovery's short form: the launched cell, components and launcher SIGKILLed (issue 12).
vigor_add_gtest(vigor_test_crash_recovery
  SOURCES test_crash_recovery.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration safety TIMEOUT 600)
add_dependencies(vigor_test_crash_recovery vigor_experiment)

# The fixed-stereo experiments (exp_fixed_stereo.cpp): the rig, the patch tracker, the stereo
# law and the gateway's screw mapping in one process.
target_link_libraries(vigor_experiment PRIVATE vigor_sim_camera vigor_marker_tracker
  vigor_ibvs_servo vigor_robot_gateway vigor_stereo vigor_goal_transfer vigor_projective)
target_link_libraries(vigor_experiment PRIVATE vigor_operator_tool)
add_dependencies(vigor_experiment stereo_sim marker_tracker ibvs_servo goal_transfer)
