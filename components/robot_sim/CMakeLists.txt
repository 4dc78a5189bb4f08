# robot_sim: the VME side (the robot controller) as its own process, for tests and the demo.
vigor_add_library(vigor_robot_sim
  SOURCES
    lib/src/sim_parameters.cpp
    lib/src/arm_simulator.cpp
    lib/src/controller_server.cpp
  PUBLIC_DEPS vigor_cell vigor_kinematics vigor_controller_link vigor_runtime_parameters Eigen3::Eigen
  DEPS spdlog::spdlog)

vigor_add_executable(robot_sim SOURCES main.cpp
  DEPS vigor_robot_sim vigor_runtime_parameters CLI11::CLI11 spdlog::spdlog)
