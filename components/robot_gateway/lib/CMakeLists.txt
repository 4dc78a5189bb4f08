# vigor_robot_gateway: screws to joint velocities, motion guards, the mode machine and its motion
# sources, and the controller link client, without DDS (components/robot_gateway/main.cpp wires it to topics).
vigor_add_library(vigor_robot_gateway
  SOURCES
    src/gateway_parameters.cpp
    src/screw_mapper.cpp
    src/motion_guards.cpp
    src/motion_source.cpp
    src/screw_source.cpp
    src/jog_source.cpp
    src/move_to_source.cpp
    src/stop_ramp_source.cpp
    src/mode_machine.cpp
    src/gateway_core.cpp
    src/controller_client.cpp
    src/answer_latency.cpp
    src/arm_interlocks.cpp
    src/round_trip.cpp
  PUBLIC_DEPS vigor_kinematics vigor_controller_link vigor_runtime_parameters Eigen3::Eigen Threads::Threads
  DEPS vigor_geometry spdlog::spdlog)
