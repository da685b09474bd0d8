find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is one executable; each TEST inside it becomes a CTest test.
# Tests that drive whole force curves carry "slow" in their file name and get a label.
# AFM_UNIT_TESTS_ONE_EXECUTABLE=ON (scripts/run-sanitizers.sh) links the unit-labelled files
# into one executable, unit_tests, instead: the same CTest tests (Suite.Name), with one
# instrumented link and one test discovery instead of one per file (docs/robustness.md).
option(AFM_UNIT_TESTS_ONE_EXECUTABLE "Link the unit-labelled test files into one executable, unit_tests" OFF)

file(GLOB AFM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

function(afm_add_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE afm_core GTest::gtest GTest::gtest_main)
  add_dependencies(${name} afmshell)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(AFM_PCH) # one PCH for all test executables (same flags), made by the first (CMakeLists.txt)
    if(AFM_TEST_PCH_OWNER)
      target_precompile_headers(${name} REUSE_FROM ${AFM_TEST_PCH_OWNER})
    else()
      target_precompile_headers(${name} PRIVATE ${AFM_PCH_HEADERS} <gtest/gtest.h>)
      set(AFM_TEST_PCH_OWNER ${name} PARENT_SCOPE)
    endif()
  endif()
  target_compile_definitions(${name} PRIVATE
    AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" AFM_BINARY="$<TARGET_FILE:afmshell>")
  set(labels unit)
  if(name MATCHES "slow|curve|paper")
    set(labels slow)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${labels}" TIMEOUT 900 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

set(unit_sources)
foreach(src ${AFM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(AFM_UNIT_TESTS_ONE_EXECUTABLE AND NOT name MATCHES "slow|curve|paper")
    list(APPEND unit_sources ${src})
  else()
    afm_add_test_executable(${name} ${src})
  endif()
endforeach()
if(unit_sources)
  afm_add_test_executable(unit_tests ${unit_sources})
endif()
