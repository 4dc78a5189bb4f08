# `vigor op`: the stored positions library, and the program against a stand-in gateway.
vigor_add_gtest(vigor_test_stored_positions
  SOURCES test_stored_positions.cpp
  DEPS vigor_operator_tool
  LABELS unit)
vigor_add_gtest(vigor_test_op_process
  SOURCES test_op_process.cpp
  DEPS vigor_operator_tool vigor_runtime vigor_runtime_process vigor_test_support
  LABELS integration
  TIMEOUT 120)
add_dependencies(vigor_test_op_process vigor_op)
