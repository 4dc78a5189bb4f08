vigor_add_gtest(test_idl_reflect
  SOURCES test_decode_messages.cpp test_idl_subset.cpp test_field_paths.cpp
  DEPS vigor_idl_reflect vigor_runtime vigor_msgs LABELS unit)
# The round-trip samples of the DDS tests (one distinctive sample of every type).
target_include_directories(test_idl_reflect PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)
