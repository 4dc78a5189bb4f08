# Recorder tools: `vigor bag` (info, recover) over vigor_mcap, `vigor record` and `vigor play`
# over vigor_dds_raw. Cores are libraries, the programs thin front-ends.
vigor_add_library(vigor_bag_core
  SOURCES src/bag_info_format.cpp src/bag_cli.cpp src/record_metadata.cpp
  PUBLIC_DEPS vigor_mcap
  DEPS CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
)
vigor_add_executable(vigor-bag SOURCES src/bag_main.cpp DEPS vigor_bag_core)

# No DDS entities: topic selection, splitting files, the command policy, QoS metadata, the
# snapshot ring and its fault trigger, the lockstep bookkeeping. Our own types (RobotStatus,
# OperatorCommand) are decoded with their generated code; idl_reflect only reads a recording's
# images by the schema it stores.
vigor_add_library(vigor_record_core
  SOURCES src/topic_filter.cpp src/split_writer.cpp src/command_policy.cpp src/qos_metadata.cpp
          src/snapshot_ring.cpp src/fault_trigger.cpp src/lockstep.cpp
  PUBLIC_DEPS vigor_mcap vigor_dds_raw vigor_bag_core
  DEPS vigor_idl_reflect vigor_msgs spdlog::spdlog
)
# DDS side: the recorder and the player.
vigor_add_library(vigor_record_dds
  SOURCES src/recorder.cpp src/player.cpp
  PUBLIC_DEPS vigor_record_core vigor_dds_raw vigor_mcap
  DEPS vigor_msgs spdlog::spdlog
)
vigor_add_executable(vigor-record SOURCES src/record_main.cpp
  DEPS vigor_record_dds vigor_runtime CLI11::CLI11 spdlog::spdlog)
vigor_add_executable(vigor-play SOURCES src/play_main.cpp
  DEPS vigor_record_dds vigor_runtime CLI11::CLI11 spdlog::spdlog)
