# Eye-in-hand model-based edge tracker (paper §2.2-2.3).
add_subdirectory(lib)
# The DDS component (main.cpp: camera/<id>/image in, tracker/pose out) is added here by the lead:
#   vigor_add_executable(edge_tracker SOURCES main.cpp DEPS vigor_edge_tracker ...)

vigor_add_executable(edge_tracker SOURCES main.cpp
  DEPS vigor_edge_tracker vigor_scene vigor_msg_convert vigor_runtime ${OpenCV_LIBS})
