# robot_gateway: the control PC side of the controller link. lib/ holds everything it does
# without DDS (vigor_robot_gateway); the lead wires it to DDS topics in main.cpp.
add_subdirectory(lib)

vigor_add_executable(robot_gateway SOURCES main.cpp DEPS vigor_robot_gateway vigor_runtime)
