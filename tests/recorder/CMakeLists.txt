# recorder_test_support.hpp: what the tests below share (child output, a directory per test,
# publishers and vigor_record on the test's domain, schemas from a file, serialized payloads).
add_library(vigor_recorder_test_support INTERFACE)
target_include_directories(vigor_recorder_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigor_recorder_test_support INTERFACE
  vigor_mcap vigor_idl_reflect vigor_runtime vigor_runtime_process vigor_test_support vigor_msgs
  GTest::gtest)

# vigor record / vigor play. Unit: topic selection, QoS metadata, playback plan, file splitting.
vigor_add_gtest(test_record_core SOURCES test_record_core.cpp
  DEPS vigor_recorder_dds vigor_msgs LABELS unit)

# Against publishers in other processes: record → info / decode, kill -9 → recover, play →
# typed subscriber, command refusal.
vigor_add_gtest(test_record_play SOURCES test_record_play.cpp
  DEPS vigor_recorder_dds vigor_recorder_test_support
  LABELS integration TIMEOUT 300)
target_include_directories(test_record_play PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)
add_dependencies(test_record_play vigor_record vigor_play vigor_bag vigor_test_topic_publisher)

# Foxglove's readers (@mcap/core, @foxglove/omgidl-serialization) on a file vigor_record made
# from real DDS samples; npm packages go into a folder this test owns. Skips without node.
vigor_add_gtest(test_record_node_check SOURCES test_record_node_check.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 600)
target_compile_definitions(test_record_node_check PRIVATE
  VIGOR_MCAP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests/mcap"
  VIGOR_RECORD_NPM_DIR="${CMAKE_CURRENT_BINARY_DIR}/mcap-npm")
add_dependencies(test_record_node_check vigor_record vigor_test_topic_publisher)

# Snapshot ring, fault trigger, loss report in MCAP Metadata (bag info), lockstep bookkeeping.
vigor_add_gtest(test_record_snapshot_core SOURCES test_record_snapshot_core.cpp
  DEPS vigor_recorder_dds vigor_recorder_bag vigor_recorder_test_support LABELS unit)
target_include_directories(test_record_snapshot_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)

# Against a publisher in another process: the loss report in a closed file and in `vigor bag
# info`; --snapshot writes the last seconds on SIGUSR1 and on a new stop reason on robot/status.
vigor_add_gtest(test_record_snapshot SOURCES test_record_snapshot.cpp
  DEPS vigor_recorder_dds vigor_recorder_bag vigor_recorder_test_support
  LABELS integration TIMEOUT 120)
add_dependencies(test_record_snapshot vigor_record vigor_bag vigor_test_topic_publisher)

# Issue 6's diagnosis claim: sim_camera + edge_tracker recorded live, the images replayed with
# --lockstep into a fresh edge_tracker reproduce every recorded pose exactly.
vigor_add_gtest(test_record_lockstep SOURCES test_record_lockstep.cpp
  DEPS vigor_dds_raw vigor_kinematics vigor_recorder_test_support
  LABELS integration TIMEOUT 180)
add_dependencies(test_record_lockstep vigor_record vigor_play sim_camera edge_tracker)
