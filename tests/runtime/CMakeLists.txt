vigor_add_gtest(test_parameters SOURCES test_parameters.cpp DEPS vigor_parameters LABELS unit)
