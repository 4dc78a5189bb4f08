vigor_add_library(vigor_launch_core SOURCES lib/src/launch_file.cpp lib/src/launcher.cpp
  PUBLIC_DEPS vigor_runtime vigor_process DEPS yaml-cpp)
target_include_directories(vigor_launch_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
vigor_add_executable(vigor SOURCES main.cpp DEPS vigor_launch_core CLI11::CLI11)
