# Issue 12: a one-host cell keeps every packet on the host (no socket on an external address, no
# DDS multicast group joined on an external interface). Serial: /proc/net/igmp is host-wide.
vigor_add_gtest(test_one_host_confinement SOURCES test_one_host_confinement.cpp
  DEPS vigor_runtime_process vigor_test_support LABELS integration TIMEOUT 120 RUN_SERIAL)
add_dependencies(test_one_host_confinement vigor robot_sim robot_gateway sim_camera
  edge_tracker pose_servo)
