# Issue 16 part 4: a program of another vendor's DDS (Eclipse Cyclone DDS, its C API, its idlc's
# types from idl/vigor_msgs) reads the compact topics of a running cell. Optional: without
# cyclonedds-dev this folder is left out and the rest builds as before.
find_package(CycloneDDS CONFIG QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS (cyclonedds-dev) not found: tests/interop (vigor_cyclone_echo, "
                 "test_cyclone_interop) is not built")
  return()
endif()

# The same IDL files fastddsgen reads, so that a changed type changes both sides. Extensibility
# `final` said explicitly: it is idlc 0.10's default (and what fastddsgen 2.3 generates), but idlc
# warns that its default may become `appendable`, which would not match Fast DDS's XCDR1 writers.
file(GLOB interop_idl_files ${PROJECT_SOURCE_DIR}/idl/vigor_msgs/*.idl)
list(SORT interop_idl_files)
idlc_generate(TARGET vigor_cyclone_idl FILES ${interop_idl_files}
  INCLUDES ${PROJECT_SOURCE_DIR}/idl/vigor_msgs DEFAULT_EXTENSIBILITY final)

# idlc_generate's INTERFACE library would compile the generated C into every target that links
# it, with that target's warnings: compile it once, here, without them (generated code).
get_target_property(interop_generated vigor_cyclone_idl INTERFACE_SOURCES)
add_library(vigor_cyclone_msgs STATIC ${interop_generated})
add_dependencies(vigor_cyclone_msgs vigor_cyclone_idl_generate)
target_include_directories(vigor_cyclone_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(vigor_cyclone_msgs PUBLIC CycloneDDS::ddsc)

# Links nothing of the project's DDS code (no Fast DDS, no vigor_msgs): a third party's program.
vigor_add_executable(vigor_cyclone_echo SOURCES cyclone_echo.cpp
  DEPS vigor_cyclone_msgs CLI11::CLI11 nlohmann_json::nlohmann_json)

# The eye-in-hand cell read through Cyclone, checked against a Fast DDS reader of the same
# samples, in a network namespace of the test's own (root, else skipped).
vigor_add_gtest(test_cyclone_interop SOURCES test_cyclone_interop.cpp
  DEPS vigor_dds_raw vigor_runtime vigor_runtime_process vigor_test_support
       nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_cyclone_interop vigor robot_sim robot_gateway sim_camera edge_tracker
  pose_servo vigor_cyclone_echo)
