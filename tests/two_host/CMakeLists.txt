# Issue 16: two hosts (vision PC, control PC) in one machine, with faults on the path between them.
add_subdirectory(net)
vigor_add_executable(vigor_link_delay SOURCES link_delay.cpp DEPS CLI11::CLI11 spdlog::spdlog)
vigor_add_executable(vigor_udp_probe SOURCES udp_probe.cpp DEPS CLI11::CLI11 spdlog::spdlog)
# Serial: it measures delays and loss, which a busy machine would blur, and it is root-only
# network plumbing that is easier to read alone in a log.
vigor_add_gtest(test_two_host_network SOURCES test_two_host_network.cpp
  DEPS vigor_two_host_network vigor_runtime_process vigor_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300 RUN_SERIAL)
add_dependencies(test_two_host_network vigor_link_delay vigor_udp_probe)
