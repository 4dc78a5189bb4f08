# What the fixed-stereo configuration (paper §3) knows about its cameras and the effector: the
# control patches' layout (a model file), the rig's calibration (a file with its residuals, made
# by `vigor calibrate-rig`), the triangulation of a patch seen by both cameras, and the camera
# calibration solve from patches shown by the robot. No DDS.
vigor_add_library(vigor_stereo
  SOURCES src/patch_layout.cpp src/rig_calibration.cpp src/triangulation.cpp
          src/calibration_solver.cpp src/patch_pose.cpp src/pixel_set_file.cpp src/ideal_pixels.cpp
  PUBLIC_DEPS vigor_geometry Eigen3::Eigen
  DEPS vigor_runtime_parameters yaml-cpp ${OpenCV_LIBS})
