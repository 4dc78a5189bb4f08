# `vigor topic`: a core library (rates, sample formatting; no DDS) and the vigor_topic program.
vigor_add_library(vigor_topic_tool
  SOURCES lib/src/rate_stats.cpp lib/src/sample_formatter.cpp
  PUBLIC_DEPS vigor_idl_reflect
  DEPS vigor_msgs)
vigor_add_executable(vigor_topic
  SOURCES main.cpp cmd_list.cpp cmd_echo.cpp cmd_hz.cpp
  DEPS vigor_topic_tool vigor_dds_raw vigor_runtime CLI11::CLI11 spdlog::spdlog)
