# goal_transfer: the fixed-stereo servo's goal through the projective 4x4 homography of paper
# §3.3-3.4 (lib: the goal from a reference and a current stereo observation, the reference
# file, the goal's life; no DDS) and its component.
vigor_add_library(vigor_goal_transfer
  SOURCES lib/src/goal_computation.cpp
  PUBLIC_DEPS vigor_projective Eigen3::Eigen
  DEPS yaml-cpp)
