# The framed, versioned binary protocol between the robot gateway (control PC) and the robot
# controller (the VME side; robot_sim in tests), and the small TCP layer both ends use.
# docs/controller-protocol.md is the specification.
find_package(ZLIB REQUIRED)  # crc32 (zlib1g-dev, already pulled in by OpenCV's and Fast DDS' -dev)
vigor_add_library(vigor_controller_link
  SOURCES
    src/protocol.cpp
    src/frame_decoder.cpp
    src/socket.cpp
    src/connection.cpp
  DEPS ZLIB::ZLIB spdlog::spdlog)
