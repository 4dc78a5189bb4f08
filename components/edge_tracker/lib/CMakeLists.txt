# The tracking step as a plain library (no DDS): node sampling, 1-D edge search, motion fields,
# robust normal equations, quality/LOST detection, initialisation, and the EdgeTracker loop.
vigor_add_library(vigor_edge_tracker
  SOURCES
    src/node_sampler.cpp
    src/image_sampling.cpp
    src/edge_search.cpp
    src/motion_field.cpp
    src/robust_weights.cpp
    src/edge_term.cpp
    src/intrinsics_prior_term.cpp
    src/pose_solver.cpp
    src/intrinsics_filter.cpp
    src/polarity_memory.cpp
    src/track_quality.cpp
    src/initialiser.cpp
    src/bsp_visibility.cpp
    src/motion_predictor.cpp
    src/joint_motion.cpp
    src/pose_verification.cpp
    src/edge_tracker.cpp
    src/tracker_parameters.cpp
  PUBLIC_DEPS vigor_geometry vigor_kinematics vigor_scene vigor_runtime_parameters Eigen3::Eigen ${OpenCV_LIBS}
  DEPS spdlog::spdlog)
