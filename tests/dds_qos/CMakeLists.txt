# QoS properties of the runtime that only show between processes: a stalled subscriber never
# slows its publishers, SIGKILL leftovers in /dev/shm and their cleanup, clean shutdown.
vigor_add_executable(vigor_test_qos_subscriber SOURCES qos_subscriber.cpp
  DEPS vigor_runtime CLI11::CLI11)

vigor_add_gtest(test_stalled_subscriber SOURCES test_stalled_subscriber.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_test_support LABELS integration TIMEOUT 120 RUN_SERIAL)
add_dependencies(test_stalled_subscriber vigor_test_qos_subscriber)

# Serial: `fastdds shm clean` acts on the whole host's /dev/shm.
vigor_add_gtest(test_shm_cleanup SOURCES test_shm_cleanup.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_test_support LABELS integration TIMEOUT 120 RUN_SERIAL)
add_dependencies(test_shm_cleanup vigor_test_qos_subscriber)

vigor_add_gtest(test_clean_shutdown SOURCES test_clean_shutdown.cpp
  DEPS vigor_runtime vigor_runtime_process vigor_test_support LABELS integration TIMEOUT 120)
add_dependencies(test_clean_shutdown vigor_test_echo_peer)
