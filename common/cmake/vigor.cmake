# Helper functions used by every CMakeLists.txt of the project.

# vigor_add_library(NAME SOURCES a.cpp ... [DEPS target ...] [PUBLIC_DEPS ...])
# A static library whose public headers are in ./include (a library of common/) or ./lib/include
# (a component's library beside its main.cpp); include them as <vigor/NAME/...>.
function(vigor_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PUBLIC_DEPS" ${ARGN})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(NOT EXISTS ${include_dir} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
    set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
  endif()
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${include_dir})
    target_compile_options(${name} PRIVATE ${VIGOR_WARNINGS})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_DEPS})
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${include_dir})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_DEPS} ${ARG_DEPS})
  endif()
endfunction()

# vigor_add_executable(NAME SOURCES main.cpp ... DEPS target ...)
# Lands in build/bin/.
function(vigor_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${VIGOR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# vigor_add_gtest(NAME SOURCES ... DEPS ... [LABELS unit|integration|safety ...] [TIMEOUT s]
#                 [RUN_SERIAL])
# One ctest entry per test binary (the binary runs all its cases); labelled so `ctest -L` picks it.
function(vigor_add_gtest name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${VIGOR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # Every test gets its own DDS domain so that tests running in parallel never hear each other.
  get_property(domain GLOBAL PROPERTY VIGOR_NEXT_TEST_DOMAIN)
  if(NOT domain)
    set(domain 10)
  endif()
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY VIGOR_NEXT_TEST_DOMAIN ${next})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "VIGOR_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};VIGOR_SOURCE_DIR=${PROJECT_SOURCE_DIR};VIGOR_DOMAIN_ID=${domain}")
  if(ARG_RUN_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

# Adds every immediate subdirectory of the current source dir that has a CMakeLists.txt, sorted,
# so that a new library, component or test folder needs no edit elsewhere.
function(vigor_add_all_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
  list(SORT children)
  foreach(child ${children})
    get_filename_component(dir ${child} DIRECTORY)
    # VIGOR_SKIP_DIRS (a ;-list like "common/scene;components/robot_sim") leaves folders out of a
    # developer's partial build.
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    if(NOT rel IN_LIST VIGOR_SKIP_DIRS)
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()
