# Recorder tools. For now the core of `vigor bag` (info, recover) over vigor_mcap; the DDS side
# of `vigor record` / `vigor play` comes later.
vigor_add_library(vigor_bag_core
  SOURCES src/bag_info_format.cpp src/bag_cli.cpp
  PUBLIC_DEPS vigor_mcap
  DEPS CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
)
vigor_add_executable(vigor-bag SOURCES src/bag_main.cpp DEPS vigor_bag_core)
