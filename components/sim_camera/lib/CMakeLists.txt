# vigor_sim_camera: what the eye-in-hand camera of the simulated cell sees (no DDS inside).
vigor_add_library(vigor_sim_camera
  SOURCES src/cell_view_config.cpp src/eye_in_hand_view.cpp
  PUBLIC_DEPS vigor_scene vigor_kinematics vigor_cell vigor_geometry vigor_runtime_parameters
              Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads)
target_compile_definitions(vigor_sim_camera PRIVATE
  VIGOR_DEFAULT_MODEL_FILE="${PROJECT_SOURCE_DIR}/deploy/models/ship_part.obj")
