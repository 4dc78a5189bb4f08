# vigor_bench_camera: gige_sim -> camera_gige -> DDS reader, every stage its own process (issue 5).
vigor_add_executable(vigor_bench_camera SOURCES main.cpp pipeline.cpp
  DEPS vigor_runtime vigor_runtime_process CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
# The programs it starts.
add_dependencies(vigor_bench_camera gige_sim camera_gige vigor_camera_probe)
