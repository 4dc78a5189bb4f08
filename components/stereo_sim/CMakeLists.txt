# stereo_sim: the fixed stereo rig of the simulated cell (paper §3). The view is
# vigor_sim_camera's RigView; main.cpp renders both cameras at one exposure time from
# robot/joint_state and publishes camera/<left|right>/{frame,image,info}.
vigor_add_executable(stereo_sim SOURCES main.cpp
  DEPS vigor_sim_camera vigor_camera_publisher vigor_runtime spdlog::spdlog)
