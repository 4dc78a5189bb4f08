# Google Benchmark of the tracking step: ./bin/vigor_bench_tracker [--benchmark_format=json]
vigor_add_executable(vigor_bench_tracker
  SOURCES bench_tracker.cpp
  DEPS vigor_edge_tracker vigor_scene vigor_geometry benchmark::benchmark)
