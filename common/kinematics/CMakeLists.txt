# Arm kinematics through Orocos KDL (the Staubli RX90 model), and the joint-space motion limits
# shared by the controller simulator and the gateway.
vigor_add_library(vigor_kinematics
  SOURCES
    src/arm_model.cpp
    src/rx90.cpp
    src/motion_limits.cpp
  PUBLIC_DEPS Eigen3::Eigen
  DEPS ${orocos_kdl_LIBRARIES})
target_include_directories(vigor_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
