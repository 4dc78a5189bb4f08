vigor_add_library(vigor_gige_sim
  SOURCES src/simulated_camera.cpp src/test_pattern.cpp
  DEPS PkgConfig::ARAVIS spdlog::spdlog vigor_runtime_parameters)
