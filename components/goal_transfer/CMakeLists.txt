# goal_transfer: the fixed-stereo servo's goal through the projective 4x4 homography of paper
# §3.3-3.4 (lib: the goal from a reference and a current stereo observation, the reference
# file, the averaging window, the workpiece monitor, the reachability check; no DDS) and its
# component.
vigor_add_library(vigor_goal_transfer
  SOURCES lib/src/goal_computation.cpp lib/src/reference_file.cpp lib/src/observation_window.cpp
          lib/src/workpiece_monitor.cpp lib/src/reachability.cpp
  PUBLIC_DEPS vigor_projective vigor_stereo vigor_kinematics Eigen3::Eigen
  DEPS vigor_runtime_parameters yaml-cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  vigor_add_executable(goal_transfer SOURCES main.cpp
    DEPS vigor_goal_transfer vigor_msg_convert vigor_runtime spdlog::spdlog)
endif()
