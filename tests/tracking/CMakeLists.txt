vigor_add_gtest(vigor_test_tracking
  SOURCES
    synthetic_images.cpp
    test_edge_search.cpp
    test_motion_field.cpp
    test_node_sampler.cpp
    test_robust_weights.cpp
    test_pose_solver.cpp
    test_initialiser.cpp
    test_edge_tracker.cpp
    test_verification_gate.cpp
    test_joint_motion.cpp
    test_tracker_parameters.cpp
  DEPS vigor_edge_tracker vigor_kinematics vigor_geometry ${OpenCV_LIBS}
  LABELS unit)

# Whole tracking step on images from the scene renderer (the simulated cell's mock-up).
vigor_add_gtest(vigor_test_tracking_scene
  SOURCES test_tracking_scene.cpp test_intrinsics_scene.cpp
  DEPS vigor_edge_tracker vigor_scene vigor_geometry ${OpenCV_LIBS}
  LABELS unit)

if(VIGOR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# edge_tracker in its own process: bad model file, initial pose from a topic, bad images.
vigor_add_gtest(vigor_test_edge_tracker_process
  SOURCES test_edge_tracker_process.cpp
  DEPS vigor_msg_convert vigor_runtime vigor_runtime_process vigor_test_support vigor_geometry
       ${OpenCV_LIBS}
  LABELS integration TIMEOUT 120)
add_dependencies(vigor_test_edge_tracker_process edge_tracker)
