# Projective geometry of an uncalibrated stereo rig (paper §3.3-3.4): the fundamental matrix
# estimated robustly and refined, canonical projective cameras, optimal triangulation to
# normalised homogeneous 4-vectors, the 4x4 space homography between two projective
# reconstructions (exact from 5 points, robust and refined from n), and the goal's transfer and
# back-projection with its predicted pixel uncertainty. No DDS, no Euclidean calibration.
vigor_add_library(vigor_projective
  SOURCES src/least_squares.cpp src/degeneracy.cpp src/homogeneous.cpp src/two_view.cpp
          src/space_homography.cpp src/goal_projection.cpp src/joint_goal.cpp
  PUBLIC_DEPS Eigen3::Eigen
  DEPS ${OpenCV_LIBS})
