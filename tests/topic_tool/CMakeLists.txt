vigor_add_executable(vigor_test_topic_publisher SOURCES topic_publisher.cpp
  DEPS vigor_runtime CLI11::CLI11)
target_include_directories(vigor_test_topic_publisher PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)

# No DDS: rate statistics and sample formatting.
vigor_add_gtest(test_topic_core SOURCES test_topic_core.cpp
  DEPS vigor_topic_tool vigor_runtime LABELS unit)
target_include_directories(test_topic_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds
                                                   ${PROJECT_SOURCE_DIR}/tests/idl_reflect)

# vigor_topic against a publisher in another process.
vigor_add_gtest(test_topic_tool SOURCES test_topic_tool.cpp
  DEPS vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 180)
add_dependencies(test_topic_tool vigor_topic vigor_test_topic_publisher)
