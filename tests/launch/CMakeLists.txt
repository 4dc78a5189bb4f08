vigor_add_executable(vigor_test_component SOURCES test_component.cpp DEPS vigor_runtime)
vigor_add_gtest(test_launch_file SOURCES test_launch_file.cpp DEPS vigor_launch LABELS unit)
vigor_add_gtest(test_launcher SOURCES test_launcher.cpp
  DEPS vigor_runtime_process vigor_test_support LABELS integration TIMEOUT 240)
add_dependencies(test_launcher vigor vigor_test_component)
