# The projective goal transfer of paper §3.3-3.4 on synthetic rigs with known truth: the
# fundamental matrix, the space homography (exact and robust), the transferred goal, and every
# degenerate input refused.
vigor_add_gtest(vigor_test_projective
  SOURCES test_space_homography.cpp test_goal_computation.cpp test_goal_life.cpp
  DEPS vigor_projective vigor_goal_transfer vigor_kinematics vigor_stereo vigor_test_support
  LABELS unit)
target_compile_definitions(vigor_test_projective PRIVATE VIGOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
