# The eye-in-hand experiment driven over DDS, as an operator would (deploy/demo.sh runs it).
vigor_add_executable(eye_in_hand_demo SOURCES main.cpp
  DEPS vigor_operator_tool vigor_runtime vigor_kinematics vigor_geometry CLI11::CLI11)
