# The fixed-stereo experiment of paper §4.1 driven over DDS, as an operator would (deploy/demo.sh
# runs it after the eye-in-hand one).
vigor_add_executable(fixed_stereo_demo SOURCES main.cpp
  DEPS vigor_operator_tool vigor_runtime vigor_kinematics vigor_geometry CLI11::CLI11)
