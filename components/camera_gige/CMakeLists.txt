# camera_gige: GigE Vision capture through Aravis (library in lib/), the commissioning tool
# vigor-camera-probe. The DDS component main.cpp comes with the runtime.
add_subdirectory(lib)
vigor_add_executable(vigor-camera-probe SOURCES probe/main.cpp
  DEPS vigor_gige_capture vigor_parameters CLI11::CLI11 spdlog::spdlog)
