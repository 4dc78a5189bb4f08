# vigor_cell: the world model of the simulated cell — what is truly where (camera mounts, the
# turntable, the part on it, the fixed stereo rig). The simulators render and move it; the experiments judge against it.
# What the gateway and the servo *believe* (their calibrations) is theirs, not this.
vigor_add_library(vigor_cell
  SOURCES src/cell_model.cpp src/cell_model_parameters.cpp src/turntable_drive.cpp
          src/stereo_rig.cpp
  PUBLIC_DEPS vigor_kinematics vigor_geometry vigor_runtime_parameters Eigen3::Eigen)
