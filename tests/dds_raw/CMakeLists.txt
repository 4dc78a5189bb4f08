vigor_add_gtest(test_dds_raw SOURCES test_dds_raw.cpp
  DEPS vigor_dds_raw vigor_idl_reflect vigor_runtime vigor_test_support
  LABELS integration TIMEOUT 180)
# Round-trip samples (tests/dds) and their expected JSON (tests/idl_reflect).
target_include_directories(test_dds_raw PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds
                                                ${PROJECT_SOURCE_DIR}/tests/idl_reflect)
