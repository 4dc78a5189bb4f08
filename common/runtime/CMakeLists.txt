vigor_add_library(vigor_runtime_parameters SOURCES src/parameters.cpp src/atomic_file.cpp DEPS yaml-cpp)

vigor_add_library(vigor_runtime
  SOURCES src/logging.cpp src/stop_signal.cpp src/qos.cpp src/participant.cpp src/health.cpp
          src/component.cpp src/input_log.cpp
  PUBLIC_DEPS vigor_msgs vigor_runtime_parameters spdlog::spdlog fastrtps fastcdr Threads::Threads
  DEPS CLI11::CLI11)
target_compile_definitions(vigor_runtime PRIVATE
  VIGOR_DEFAULT_PROFILES="${PROJECT_SOURCE_DIR}/deploy/dds/one-host.xml")

vigor_add_library(vigor_runtime_process SOURCES src/process.cpp src/orphaned_segments.cpp PUBLIC_DEPS Threads::Threads)
