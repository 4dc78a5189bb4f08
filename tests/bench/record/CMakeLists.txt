# vigor_bench_record (issue 6, item 5): vigor_record under camera-and-servo load from a publisher
# process; lost samples, MB/s written, the recorder's CPU and peak RSS, one JSON line per case.
vigor_add_executable(vigor_bench_record SOURCES main.cpp proc_stats.cpp
  DEPS vigor_recorder_bag vigor_mcap vigor_runtime_process CLI11::CLI11 nlohmann_json::nlohmann_json)
vigor_add_executable(vigor_bench_record_publisher SOURCES publisher_main.cpp
  DEPS vigor_runtime CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
# The programs it starts.
add_dependencies(vigor_bench_record vigor_record vigor_bench_record_publisher)
