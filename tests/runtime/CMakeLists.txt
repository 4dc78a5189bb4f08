vigor_add_gtest(test_parameters SOURCES test_parameters.cpp DEPS vigor_parameters LABELS unit)
vigor_add_gtest(test_latest_value SOURCES test_latest_value.cpp DEPS vigor_runtime LABELS unit)
