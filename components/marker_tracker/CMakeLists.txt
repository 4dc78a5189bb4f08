# marker_tracker: the fixed-stereo cell's control patches (paper §3) found and identified in
# each camera's image (lib: blob detector, identification from the layout's geometry, tracking
# with small windows; no DDS); main.cpp pairs the two cameras' frames by stamp and publishes
# markers/<camera>/points.
vigor_add_library(vigor_marker_tracker
  SOURCES lib/src/blob_detector.cpp lib/src/patch_identifier.cpp lib/src/patch_tracker.cpp
  PUBLIC_DEPS vigor_stereo vigor_geometry ${OpenCV_LIBS} Eigen3::Eigen)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  vigor_add_executable(marker_tracker SOURCES main.cpp
    DEPS vigor_marker_tracker vigor_stereo vigor_msg_convert vigor_runtime spdlog::spdlog)
endif()
