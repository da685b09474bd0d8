cmake_minimum_required(VERSION 3.20)
project(afmshell VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Hardening builds (docs/robustness.md). AFM_SANITIZE=ON instruments everything with
# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/run-sanitizers.sh, build-asan/);
# AFM_FUZZ=ON (clang only) adds libFuzzer coverage to everything and builds fuzz/
# (scripts/fuzz.sh, build-fuzz/).
option(AFM_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(AFM_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(AFM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AFM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AFM_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(SUNDIALS REQUIRED COMPONENTS cvodes kinsol nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)
find_package(GSL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(libzip REQUIRED) # JPK .jpk-force archives (src/io/import_jpk_force.cpp)

file(GLOB_RECURSE AFM_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/sim/*.cpp
  ${CMAKE_SOURCE_DIR}/src/model/*.cpp
  ${CMAKE_SOURCE_DIR}/src/io/*.cpp
  ${CMAKE_SOURCE_DIR}/src/shooting/*.cpp
  ${CMAKE_SOURCE_DIR}/src/fem/*.cpp
  ${CMAKE_SOURCE_DIR}/src/path/*.cpp
  ${CMAKE_SOURCE_DIR}/src/observe/*.cpp
  ${CMAKE_SOURCE_DIR}/src/analysis/*.cpp)
add_library(afm_core STATIC ${AFM_CORE_SOURCES})
set_target_properties(afm_core PROPERTIES POSITION_INDEPENDENT_CODE ON) # linked into the Python module
target_include_directories(afm_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_options(afm_core PRIVATE -Wall -Wextra)
target_link_libraries(afm_core PUBLIC
  SUNDIALS::cvodes SUNDIALS::kinsol SUNDIALS::nvecserial
  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  Eigen3::Eigen Boost::boost GSL::gsl tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  libzip::zip)

file(GLOB AFM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
add_executable(afmshell ${AFM_APP_SOURCES})
target_link_libraries(afmshell PRIVATE afm_core CLI11::CLI11)
target_compile_options(afmshell PRIVATE -Wall -Wextra)
target_compile_definitions(afmshell PRIVATE AFM_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/validation/plot_curve.py")

# Build speed, both OFF by default (a developer's build is unchanged); CI's scripts turn them on
# (scripts/run-tests.sh, scripts/run-sanitizers.sh; measured in docs/benchmarks.md, "CI time").
# AFM_PCH: the heavy third-party headers parsed once per target instead of once per file (one
# PCH for afm_core, one shared by the test executables; -fPIC differs between them). Not for
# afmshell: with gcc its files got slower (the PCH's inline code is generated in every file).
# AFM_UNITY_BUILD: afm_core's files compiled in batches (CMake UNITY_BUILD). Files kept out of
# the batches: src/shooting/* and src/analysis/diagnose* (file-local names that clash, edited
# elsewhere) and fem_solver.cpp (the largest file alone); a new file-local helper whose name is
# already used file-locally in another src/ file breaks only this build: rename it or list it here.
option(AFM_PCH "Precompile the heavy third-party headers (Eigen, nlohmann::json, Boost.Math, gtest)" OFF)
option(AFM_UNITY_BUILD "Compile afm_core in unity batches" OFF)
set(AFM_UNITY_BATCH_SIZE 8 CACHE STRING "Files per unity batch of afm_core (AFM_UNITY_BUILD)")
set(AFM_PCH_HEADERS <algorithm> <cmath> <filesystem> <fstream> <functional> <map> <memory>
    <optional> <sstream> <string> <vector> <Eigen/Dense> <nlohmann/json.hpp>
    <boost/math/tools/roots.hpp>)
if(AFM_PCH)
  target_precompile_headers(afm_core PRIVATE ${AFM_PCH_HEADERS})
endif()
if(AFM_UNITY_BUILD)
  set_target_properties(afm_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${AFM_UNITY_BATCH_SIZE})
  file(GLOB AFM_UNITY_SKIP ${CMAKE_SOURCE_DIR}/src/shooting/*.cpp ${CMAKE_SOURCE_DIR}/src/analysis/diagnose*.cpp)
  set_source_files_properties(${AFM_UNITY_SKIP} ${CMAKE_SOURCE_DIR}/src/fem/fem_solver.cpp
    TARGET_DIRECTORY afm_core PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()

# `afmshell sweep` under mpirun/srun splits the points over the ranks (src/app/sweep_mpi.*,
# docs/sweeps.md) where MPI is found; never in the instrumented builds. Without it the sweep
# runs on one process as before and refuses a multi-rank launch.
option(AFM_MPI "Link afmshell with MPI where found (afmshell sweep under mpirun)" ON)
if(AFM_MPI AND NOT AFM_SANITIZE AND NOT AFM_FUZZ)
  set(MPI_CXX_SKIP_MPICXX ON) # the C API only, not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(afmshell PRIVATE MPI::MPI_CXX)
    target_compile_definitions(afmshell PRIVATE AFM_HAVE_MPI)
    message(STATUS "afmshell sweep: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE})")
  else()
    message(STATUS "afmshell sweep: MPI not found, built without it")
  endif()
endif()

option(AFM_BUILD_TESTS "Build the test suite" ON)
if(AFM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(EXISTS ${CMAKE_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()

option(AFM_BUILD_BENCH "Build the benchmarks" ON)
if(AFM_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The Python module (python/, docs/python.md), where pybind11 is found; never instrumented.
option(AFM_PYTHON "Build the Python module afmshell where pybind11 is found" ON)
if(AFM_PYTHON AND NOT AFM_SANITIZE AND NOT AFM_FUZZ AND EXISTS ${CMAKE_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

if(AFM_FUZZ)
  add_subdirectory(fuzz)
endif()
