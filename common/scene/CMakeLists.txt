# CAD model (OBJ, ViSP .cao and STL readers, the forgiving model builder, ViSP .cao writer), BSP hidden-line removal (paper §2.3.1-2.3.2) and the
# synthetic scene renderer of the simulated cell.
vigor_add_library(vigor_scene
  SOURCES
    src/model_loader.cpp
    src/obj_reader.cpp
    src/cao_reader.cpp
    src/stl_reader.cpp
    src/model_builder.cpp
    src/model_repair.cpp
    src/model.cpp
    src/polygon.cpp
    src/bsp.cpp
    src/visibility_exact.cpp
    src/visibility_layer_map.cpp
    src/visibility_reference.cpp
    src/canvas.cpp
    src/manufacturing_error.cpp
    src/renderer.cpp
    src/background.cpp
    src/chessboard.cpp
    src/planar_target.cpp
  PUBLIC_DEPS vigor_geometry Eigen3::Eigen ${OpenCV_LIBS}
  DEPS spdlog::spdlog)
