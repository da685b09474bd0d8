# The Python module afmshell (docs/python.md): build-dir/python/afmshell/ holds the package
# (__init__.py and the compiled _afmshell), so PYTHONPATH=build-dir/python finds it.
# Debian's python3 (/usr/bin/python3) unless Python_EXECUTABLE says otherwise: the module is
# built for one interpreter, and CI has only Debian's.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "afmshell Python module: not built (pybind11 or Python development files not found; "
                 "apt-get install pybind11-dev python3-pybind11, or -DAFM_PYTHON=OFF)")
  return()
endif()
message(STATUS "afmshell Python module: ${CMAKE_BINARY_DIR}/python/afmshell for ${Python_EXECUTABLE}")

set(AFM_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/afmshell)
pybind11_add_module(_afmshell MODULE
  module.cpp case_bindings.cpp run_bindings.cpp sweep_bindings.cpp
  ${CMAKE_SOURCE_DIR}/src/app/run_overrides.cpp  # the command line's [run] override rules
  ${CMAKE_SOURCE_DIR}/src/app/data_options.cpp  # and its DATA options (--spring-constant, ...)
  ${CMAKE_SOURCE_DIR}/src/app/usable_cpus.cpp)  # the default of --threads
target_link_libraries(_afmshell PRIVATE afm_core CLI11::CLI11)
target_compile_options(_afmshell PRIVATE -Wall -Wextra)
set_target_properties(_afmshell PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${AFM_PYTHON_PACKAGE})
configure_file(afmshell/__init__.py ${AFM_PYTHON_PACKAGE}/__init__.py COPYONLY)

if(AFM_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python_module PROPERTIES
    LABELS slow TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;AFMSHELL_BIN=$<TARGET_FILE:afmshell>;AFM_SOURCE_DIR=${CMAKE_SOURCE_DIR};MPLBACKEND=Agg")
endif()
