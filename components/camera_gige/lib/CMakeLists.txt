vigor_add_library(vigor_camera_gige
  SOURCES
    src/aravis_support.cpp
    src/camera_config.cpp
    src/camera_session.cpp
    src/clock_offset.cpp
    src/gige_camera.cpp
    src/pixel_format.cpp
  DEPS PkgConfig::ARAVIS spdlog::spdlog vigor_runtime_parameters Threads::Threads)
