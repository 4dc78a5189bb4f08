# camera_gige: GigE Vision capture through Aravis (library in lib/), the commissioning tool
# vigor-camera-probe, and the DDS component camera_gige (main.cpp).
add_subdirectory(lib)
vigor_add_executable(vigor-camera-probe SOURCES probe/main.cpp
  DEPS vigor_gige_capture vigor_parameters CLI11::CLI11 spdlog::spdlog)
vigor_add_executable(camera_gige SOURCES main.cpp
  DEPS vigor_gige_capture vigor_camera_publisher vigor_geometry vigor_runtime spdlog::spdlog)
