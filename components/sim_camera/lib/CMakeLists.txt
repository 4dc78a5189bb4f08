# vigor_sim_camera: what the simulated cell's cameras see, the eye-in-hand one and the fixed
# stereo rig's (no DDS inside).
vigor_add_library(vigor_sim_camera
  SOURCES src/render_config.cpp src/cell_view_config.cpp src/eye_in_hand_view.cpp src/rig_view.cpp
          src/exposure_clock.cpp src/joint_inbox.cpp src/world_displacements.cpp
  PUBLIC_DEPS vigor_scene vigor_kinematics vigor_cell vigor_stereo vigor_geometry vigor_runtime_parameters
              Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads
  DEPS spdlog::spdlog)
target_compile_definitions(vigor_sim_camera PRIVATE
  VIGOR_DEFAULT_MODEL_FILE="${PROJECT_SOURCE_DIR}/deploy/models/ship_part.obj"
  VIGOR_DEFAULT_RIG_MODEL_FILE="${PROJECT_SOURCE_DIR}/deploy/models/hull_block.obj"
  VIGOR_DEFAULT_PATCHES_FILE="${PROJECT_SOURCE_DIR}/deploy/models/effector_patches.yaml"
  VIGOR_DEFAULT_TARGETS_FILE="${PROJECT_SOURCE_DIR}/deploy/models/workpiece_targets.yaml")
