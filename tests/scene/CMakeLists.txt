# Tests of vigor_scene: OBJ reader and model building, .cao/STL import, BSP visibility against ray
# casting, scene renderer.
foreach(name test_scene_model test_model_import test_bsp_visibility test_scene_renderer)
  vigor_add_gtest(${name} SOURCES ${name}.cpp DEPS vigor_scene vigor_test_support spdlog::spdlog LABELS unit)
  target_compile_definitions(${name} PRIVATE VIGOR_SCENE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

if(VIGOR_BUILD_BENCHMARKS)
  vigor_add_executable(vigor_bench_scene SOURCES bench_scene.cpp DEPS vigor_scene benchmark::benchmark)
  target_compile_definitions(vigor_bench_scene PRIVATE VIGOR_SCENE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
