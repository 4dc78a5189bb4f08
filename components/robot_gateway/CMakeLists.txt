# robot_gateway: the control PC side of the controller link. lib/ holds everything it does
# without DDS (vigor_gateway_core); the lead wires it to DDS topics in main.cpp.
add_subdirectory(lib)

vigor_add_executable(robot_gateway SOURCES main.cpp DEPS vigor_gateway_core vigor_runtime)
