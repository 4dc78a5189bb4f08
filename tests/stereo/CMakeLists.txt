# The fixed-stereo configuration's libraries (paper §3): patch layout and rig calibration files,
# the rig's rendered view, patch detection, identification and tracking, triangulation, the
# calibration solve, the image-based servo law, and the workpiece's coded targets (code set,
# layout file, detection in the rendered views).
vigor_add_gtest(vigor_test_stereo
  SOURCES test_stereo_files.cpp test_rig_view.cpp test_patch_tracking.cpp
          test_rig_calibration.cpp test_ibvs_law.cpp test_coded_targets.cpp
          test_target_detection.cpp
  DEPS vigor_stereo vigor_sim_camera vigor_marker_tracker vigor_ibvs_servo vigor_kinematics
       vigor_runtime_parameters vigor_test_support
  LABELS unit)
target_compile_definitions(vigor_test_stereo PRIVATE
  VIGOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
