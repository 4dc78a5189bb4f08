# camera_gige: GigE Vision capture through Aravis (library in lib/), the commissioning tool
# vigor_camera_probe, and the DDS component camera_gige (main.cpp).
add_subdirectory(lib)
vigor_add_executable(vigor_camera_probe SOURCES probe/main.cpp
  DEPS vigor_camera_gige vigor_runtime_parameters CLI11::CLI11 spdlog::spdlog)
vigor_add_executable(camera_gige SOURCES main.cpp
  DEPS vigor_camera_gige vigor_camera_publisher vigor_geometry vigor_runtime spdlog::spdlog)
