# gige_sim: a GigE Vision camera on loopback (Aravis ArvGvFakeCamera) fed by a frame source: the
# stock ramp, or with --cell (source=cell) the eye-in-hand view and with source=rig one camera of
# the fixed stereo rig, rendered from robot/joint_state.
add_subdirectory(lib)
vigor_add_executable(gige_sim SOURCES main.cpp cell_frame_source.cpp
  DEPS vigor_gige_sim vigor_sim_camera vigor_runtime vigor_runtime_parameters CLI11::CLI11
       spdlog::spdlog yaml-cpp)
