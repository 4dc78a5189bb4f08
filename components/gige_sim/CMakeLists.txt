# gige_sim: a GigE Vision camera on loopback (Aravis ArvGvFakeCamera) fed by a frame source.
add_subdirectory(lib)
vigor_add_executable(vigor-gige-sim SOURCES main.cpp
  DEPS vigor_gige_sim vigor_parameters CLI11::CLI11 spdlog::spdlog)
