# The documentation's commands: how a Markdown code block is read (unit), and every command shown
# run as written or with --help (integration; the lists are in test_doc_commands.cpp). It runs
# the benchmarks and experiments the docs show, so it needs them built.
add_library(vigor_markdown_commands STATIC markdown_commands.cpp)
target_compile_options(vigor_markdown_commands PRIVATE ${VIGOR_WARNINGS})
target_include_directories(vigor_markdown_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

vigor_add_gtest(test_markdown_commands SOURCES test_markdown_commands.cpp
  DEPS vigor_markdown_commands LABELS unit)

if(VIGOR_BUILD_BENCHMARKS)
  # Serial: the commands include timing benchmarks, the fixed GigE Vision port and whole cells.
  vigor_add_gtest(test_doc_commands SOURCES test_doc_commands.cpp
    DEPS vigor_markdown_commands vigor_runtime_process vigor_test_support
    LABELS integration TIMEOUT 3600 RUN_SERIAL)
endif()
