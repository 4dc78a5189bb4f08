# `vigor op`: operator commands and cell status. The library also holds the cell client the
# operator programs share (the demos, vigor calibrate-rig).
vigor_add_library(vigor_operator_tool SOURCES lib/src/stored_positions.cpp lib/src/cell_client.cpp
  PUBLIC_DEPS vigor_runtime vigor_kinematics DEPS yaml-cpp spdlog::spdlog)
vigor_add_executable(vigor_op SOURCES main.cpp DEPS vigor_runtime vigor_operator_tool CLI11::CLI11)
