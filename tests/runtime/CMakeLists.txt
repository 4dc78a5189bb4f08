vigor_add_gtest(test_parameters SOURCES test_parameters.cpp DEPS vigor_runtime_parameters LABELS unit)
vigor_add_gtest(test_latest_value SOURCES test_latest_value.cpp test_remote_clock.cpp DEPS vigor_runtime
  LABELS unit)
vigor_add_gtest(test_child_descriptors SOURCES test_child_descriptors.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_test_support LABELS unit)
