vigor_add_gtest(test_mcap_round_trip SOURCES test_round_trip.cpp DEPS vigor_mcap LABELS unit)
vigor_add_gtest(test_mcap_truncation_recover SOURCES test_truncation_recover.cpp DEPS vigor_mcap
  LABELS unit)
vigor_add_gtest(test_mcap_crc_and_filters SOURCES test_crc_and_filters.cpp DEPS vigor_mcap
  LABELS unit)
vigor_add_gtest(test_mcap_write_errors SOURCES test_write_errors.cpp DEPS vigor_mcap LABELS unit
  RUN_SERIAL)

# Independent check with Foxglove's npm readers (node + npm registry; skips without node).
vigor_add_gtest(test_mcap_node_check SOURCES test_node_check.cpp
  DEPS vigor_mcap vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 600)
target_compile_definitions(test_mcap_node_check PRIVATE
  VIGOR_MCAP_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  VIGOR_MCAP_NPM_DIR="${CMAKE_CURRENT_BINARY_DIR}/mcap-npm")

vigor_add_gtest(test_bag_cli SOURCES test_bag_cli.cpp
  DEPS vigor_recorder_bag nlohmann_json::nlohmann_json LABELS unit)

if(VIGOR_BUILD_BENCHMARKS)
  vigor_add_executable(vigor_bench_mcap_write SOURCES bench_mcap_write.cpp DEPS vigor_mcap)
  # Ours against zlib's crc32 (docs/results.md: why common/mcap keeps a CRC-32 of its own).
  find_package(ZLIB REQUIRED)
  vigor_add_executable(vigor_bench_crc32 SOURCES bench_crc32.cpp
    DEPS vigor_mcap ZLIB::ZLIB benchmark::benchmark)
endif()
