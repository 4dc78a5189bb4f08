# Robot side: kinematics, controller link protocol, controller simulator, gateway core.
vigor_add_gtest(vigor_test_kinematics
  SOURCES test_kinematics.cpp test_motion_limits.cpp
  DEPS vigor_kinematics
  LABELS unit)
vigor_add_gtest(vigor_test_controller_link
  SOURCES test_protocol.cpp test_connection.cpp
  DEPS vigor_controller_link Threads::Threads
  LABELS unit)
vigor_add_gtest(vigor_test_robot_sim_unit
  SOURCES test_arm_simulator.cpp
  DEPS vigor_robot_sim
  LABELS unit safety)
vigor_add_gtest(vigor_test_robot_sim_tcp
  SOURCES test_robot_sim_tcp.cpp test_robot_sim_process.cpp
  DEPS vigor_robot_sim vigor_runtime_process vigor_test_support Threads::Threads
  LABELS integration safety
  TIMEOUT 120
  RUN_SERIAL)
vigor_add_gtest(vigor_test_gateway_core
  SOURCES test_screw_mapper.cpp test_motion_guards.cpp test_gateway_core.cpp
          test_gateway_mode_machine.cpp test_arm_interlocks.cpp test_gateway_round_trip.cpp
  DEPS vigor_robot_gateway vigor_geometry ${orocos_kdl_LIBRARIES}
  LABELS unit safety)
target_include_directories(vigor_test_gateway_core PRIVATE ${orocos_kdl_INCLUDE_DIRS})
vigor_add_gtest(vigor_test_gateway_link
  SOURCES test_gateway_link.cpp
  DEPS vigor_robot_gateway vigor_robot_sim vigor_test_support Threads::Threads
  LABELS integration safety
  TIMEOUT 120
  RUN_SERIAL)
# Its own binary: it replaces the global operator new to count the real-time thread's allocations.
vigor_add_gtest(vigor_test_realtime_allocations
  SOURCES test_realtime_allocations.cpp
  DEPS vigor_robot_gateway vigor_robot_sim vigor_runtime vigor_test_support Threads::Threads
  LABELS integration safety
  TIMEOUT 60)
