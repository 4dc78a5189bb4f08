# Recorder tools: `vigor bag` (info, recover) over vigor_mcap, `vigor record` and `vigor play`
# over vigor_dds_raw. Cores are libraries, the programs thin front-ends.
vigor_add_library(vigor_recorder_bag
  SOURCES lib/src/bag_info_format.cpp lib/src/bag_cli.cpp lib/src/record_metadata.cpp
  PUBLIC_DEPS vigor_mcap
  DEPS CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
)
vigor_add_executable(vigor_bag SOURCES bag_main.cpp DEPS vigor_recorder_bag)

# No DDS entities: topic selection, splitting files, the command policy, QoS metadata, the
# snapshot ring and its fault trigger, the lockstep bookkeeping. Our own types (RobotStatus,
# OperatorCommand) are decoded with their generated code; idl_reflect only reads a recording's
# images by the schema it stores.
vigor_add_library(vigor_recorder
  SOURCES lib/src/topic_filter.cpp lib/src/split_writer.cpp lib/src/command_policy.cpp lib/src/qos_metadata.cpp
          lib/src/snapshot_ring.cpp lib/src/fault_trigger.cpp lib/src/lockstep.cpp
  PUBLIC_DEPS vigor_mcap vigor_dds_raw vigor_recorder_bag
  DEPS vigor_idl_reflect vigor_msgs spdlog::spdlog
)
# DDS side: the recorder and the player.
vigor_add_library(vigor_recorder_dds
  SOURCES lib/src/recorder.cpp lib/src/player.cpp
  PUBLIC_DEPS vigor_recorder vigor_dds_raw vigor_mcap
  DEPS vigor_msgs spdlog::spdlog
)
vigor_add_executable(vigor_record SOURCES record_main.cpp
  DEPS vigor_recorder_dds vigor_runtime CLI11::CLI11 spdlog::spdlog)
vigor_add_executable(vigor_play SOURCES play_main.cpp
  DEPS vigor_recorder_dds vigor_runtime CLI11::CLI11 spdlog::spdlog)
