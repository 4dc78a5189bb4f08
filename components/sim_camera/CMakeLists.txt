# sim_camera: the simulated eye-in-hand camera. lib/ renders the cell from the joints
# (vigor_sim_camera); main.cpp wires it to robot/joint_state and, through vigor_camera_publisher,
# to the camera topics.
add_subdirectory(lib)
vigor_add_executable(sim_camera SOURCES main.cpp
  DEPS vigor_sim_camera vigor_camera_publisher vigor_runtime spdlog::spdlog)
