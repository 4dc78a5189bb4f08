# ViSP's model-based edge tracker for the tracker_vs_visp experiment: an optional dependency of
# the experiments only (Debian 12: libvisp-mbt-dev, `VIGOR_WITH_VISP=1 deploy/install-deps.sh`).
# Always defines the target vigor_visp_tracker: the adapter with VIGOR_HAVE_VISP when ViSP is
# found, an empty interface otherwise (tracker_vs_visp then says it was built without ViSP).
#
# In its own directory because VISPConfig.cmake sets CMAKE_CXX_STANDARD 11 and adds to
# CMAKE_CXX_FLAGS for the directory that finds it. The adapter is C++17: ViSP 3.5's headers
# declare constructors as `vpArray2D<Type>()`, which C++20 refuses; no ViSP header reaches the
# C++20 code (visp_edge_tracker.hpp has no ViSP type).
option(VIGOR_WITH_VISP "Build tracker_vs_visp against ViSP when it is installed" ON)
if(VIGOR_WITH_VISP)
  find_package(VISP QUIET COMPONENTS mbt)
endif()
if(NOT VIGOR_WITH_VISP)
  set(VISP_FOUND FALSE)
elseif(VISP_FOUND)
  set(visp_include_dirs ${VISP_INCLUDE_DIRS})
  set(visp_libraries ${VISP_LIBRARIES})
else()
  # Debian's libvisp-*-dev packages carry headers and libraries but no VISPConfig.cmake (that
  # comes with libvisp-dev, which pulls ~125 MB of other dependencies): find them directly.
  find_path(VIGOR_VISP_INCLUDE_DIR visp3/mbt/vpMbGenericTracker.h
            PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE})
  set(visp_include_dirs ${VIGOR_VISP_INCLUDE_DIR})
  set(visp_libraries)
  foreach(module mbt me visual_features vision klt core)
    find_library(VIGOR_VISP_${module}_LIBRARY visp_${module})
    list(APPEND visp_libraries ${VIGOR_VISP_${module}_LIBRARY})
  endforeach()
  if(VIGOR_VISP_INCLUDE_DIR AND NOT visp_libraries MATCHES "NOTFOUND")
    set(VISP_FOUND TRUE)
  endif()
endif()

if(NOT VISP_FOUND)
  message(STATUS "ViSP (libvisp-mbt-dev) not found: tracker_vs_visp is built without it")
  # The settings struct (visp_edge_tracker.hpp, no ViSP type) is still what the data files set.
  add_library(vigor_visp_tracker INTERFACE)
  target_include_directories(vigor_visp_tracker INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  return()
endif()
message(STATUS "ViSP found: tracker_vs_visp compares with vpMbGenericTracker")

add_library(vigor_visp_tracker STATIC visp_edge_tracker.cpp)
set_target_properties(vigor_visp_tracker PROPERTIES CXX_STANDARD 17)
target_compile_options(vigor_visp_tracker PRIVATE ${VIGOR_WARNINGS})
target_compile_definitions(vigor_visp_tracker PUBLIC VIGOR_HAVE_VISP)
target_include_directories(vigor_visp_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(vigor_visp_tracker SYSTEM PRIVATE ${visp_include_dirs})
target_link_libraries(vigor_visp_tracker PUBLIC vigor_geometry Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE ${visp_libraries})

# The .cao export read back by ViSP, whose tracker then holds the true pose on a clean frame.
vigor_add_gtest(vigor_test_visp_cao
  SOURCES test_visp_cao.cpp
  DEPS vigor_visp_tracker vigor_experiment_scenes vigor_scene vigor_geometry ${OpenCV_LIBS}
  LABELS integration TIMEOUT 120)
set_target_properties(vigor_test_visp_cao PROPERTIES CXX_STANDARD 20)
