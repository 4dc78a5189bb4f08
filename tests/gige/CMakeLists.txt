# GigE Vision capture (camera_gige) and the simulated camera (gige_sim).
vigor_add_gtest(test_gige_units
  SOURCES test_clock_offset.cpp test_pixel_format.cpp test_test_pattern.cpp test_camera_config.cpp
  DEPS vigor_camera_gige vigor_gige_sim vigor_runtime_parameters PkgConfig::ARAVIS
  LABELS unit)

add_library(vigor_gige_test_support STATIC support/fake_camera_process.cpp)
target_include_directories(vigor_gige_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(vigor_gige_test_support PUBLIC vigor_camera_gige vigor_runtime_process
  vigor_test_support Threads::Threads)
target_compile_options(vigor_gige_test_support PRIVATE ${VIGOR_WARNINGS})

# Each test starts its own fake camera on 127.0.0.1: GVCP's port 3956 is fixed, so these run
# one at a time (RUN_SERIAL), also against other suites that serve a camera on loopback.
vigor_add_gtest(test_gige_capture
  SOURCES test_gige_capture.cpp
  DEPS vigor_gige_test_support vigor_camera_gige vigor_gige_sim spdlog::spdlog
  LABELS integration TIMEOUT 300 RUN_SERIAL)
vigor_add_gtest(test_gige_sim
  SOURCES test_gige_sim.cpp
  DEPS vigor_gige_test_support vigor_camera_gige vigor_gige_sim spdlog::spdlog
  LABELS integration TIMEOUT 300 RUN_SERIAL)
vigor_add_gtest(test_camera_probe
  SOURCES test_camera_probe.cpp
  DEPS vigor_gige_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
# The probe and the simulator must be built for the process tests.
add_dependencies(test_camera_probe vigor_camera_probe)
add_dependencies(test_gige_sim gige_sim)

vigor_add_gtest(test_calibrate_camera
  SOURCES test_calibrate_camera.cpp
  DEPS vigor_calibration_tool vigor_geometry ${OpenCV_LIBS}
  LABELS unit TIMEOUT 300)

# The camera_gige DDS component in its own process against the stock fake camera.
vigor_add_gtest(test_camera_gige_component
  SOURCES test_camera_gige_component.cpp
  DEPS vigor_gige_test_support vigor_gige_sim vigor_runtime vigor_runtime_process vigor_test_support
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_camera_gige_component camera_gige)

# gige_sim --cell: the rendered cell through the GigE Vision stack.
vigor_add_gtest(test_gige_sim_cell
  SOURCES test_gige_sim_cell.cpp
  DEPS vigor_gige_test_support vigor_camera_gige vigor_sim_camera vigor_runtime vigor_runtime_process
       vigor_test_support ${OpenCV_LIBS}
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_gige_sim_cell gige_sim)

# gige_sim source=rig: the fixed stereo rig as two GigE cameras on 127.0.0.2 and 127.0.0.3 (in a
# network namespace of the test's own, whose lo carries them: needs root, else skipped).
vigor_add_gtest(test_gige_sim_rig
  SOURCES test_gige_sim_rig.cpp
  DEPS vigor_camera_gige vigor_sim_camera vigor_geometry vigor_kinematics vigor_runtime
       vigor_runtime_parameters vigor_runtime_process vigor_test_support ${OpenCV_LIBS}
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_gige_sim_rig gige_sim)
