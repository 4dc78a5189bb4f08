# vigor_bench_transport: issue 2's transport benchmark (docs/results.md, "Transport (issue 2)").
if(NOT VIGOR_BUILD_BENCHMARKS)
  return()
endif()
vigor_add_executable(vigor_bench_transport
  SOURCES main.cpp cases.cpp frame_sources.cpp memcpy_reference.cpp peer.cpp sender.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_test_support CLI11::CLI11 nlohmann_json::nlohmann_json
       spdlog::spdlog)
