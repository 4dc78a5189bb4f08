# `vigor op`: operator commands and cell status.
vigor_add_library(vigor_operator_tool SOURCES lib/src/stored_positions.cpp DEPS yaml-cpp)
vigor_add_executable(vigor_op SOURCES main.cpp DEPS vigor_runtime vigor_operator_tool CLI11::CLI11)
