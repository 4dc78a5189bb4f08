# vigor_bench_two_host (issue 16): screw and image latency and loss from the vision host to the
# control host over the two-host network of tests/two_host, with the two-host profiles.
if(NOT VIGOR_BUILD_BENCHMARKS)
  return()
endif()
vigor_add_executable(vigor_bench_two_host SOURCES main.cpp cases.cpp endpoints.cpp
  DEPS vigor_two_host_network vigor_test_support vigor_runtime vigor_runtime_process
       CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
# The profiles it runs by default, deploy/dds/vision-pc.xml and control-pc.xml, as they are.
target_compile_definitions(vigor_bench_two_host PRIVATE
  VIGOR_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
# Serial: it measures latency, which a busy machine would blur, and it builds namespaces.
vigor_add_gtest(test_bench_two_host SOURCES test_bench_two_host.cpp
  DEPS vigor_two_host_network vigor_test_support vigor_runtime_process
       nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_bench_two_host vigor_bench_two_host)
