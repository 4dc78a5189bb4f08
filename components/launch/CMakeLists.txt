# The `vigor` command: the launcher (lib/: launch files, process supervision) and the dispatcher
# that runs every other tool (main.cpp).
vigor_add_library(vigor_launch SOURCES lib/src/launch_file.cpp lib/src/launcher.cpp
  PUBLIC_DEPS vigor_runtime vigor_runtime_process DEPS yaml-cpp)
vigor_add_executable(vigor SOURCES main.cpp DEPS vigor_launch CLI11::CLI11)
