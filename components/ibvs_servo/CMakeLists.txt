# ibvs_servo: the fixed-stereo image-based servo of paper §3.2 (lib: the image Jacobian, the
# screw transform, the stacked stereo law, where the patches are in 3-D, the taught image goal;
# no DDS) and its component.
vigor_add_library(vigor_ibvs_servo
  SOURCES lib/src/interaction_matrix.cpp lib/src/stereo_ibvs_law.cpp lib/src/patch_points.cpp
          lib/src/image_goal.cpp
  PUBLIC_DEPS vigor_stereo vigor_geometry Eigen3::Eigen
  DEPS vigor_runtime_parameters yaml-cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  vigor_add_executable(ibvs_servo SOURCES main.cpp
    DEPS vigor_ibvs_servo vigor_msg_convert vigor_runtime spdlog::spdlog)
endif()
