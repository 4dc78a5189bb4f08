# `vigor topic`: a core library (rates, sample formatting; no DDS) and the vigor-topic program.
vigor_add_library(vigor_topic_core
  SOURCES src/rate_stats.cpp src/sample_formatter.cpp
  PUBLIC_DEPS vigor_idl_reflect
  DEPS vigor_msgs)
vigor_add_executable(vigor-topic
  SOURCES src/main.cpp src/cmd_list.cpp src/cmd_echo.cpp src/cmd_hz.cpp
  DEPS vigor_topic_core vigor_dds_raw vigor_runtime CLI11::CLI11 spdlog::spdlog)
