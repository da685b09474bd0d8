# libFuzzer targets (scripts/fuzz.sh builds them into build-fuzz/, scripts/run-sanitizers.sh
# into build-asan/ for a smoke run). Every fuzz/fuzz_*.cpp is one target; the top-level
# AFM_FUZZ=ON has already added -fsanitize=fuzzer-no-link (coverage) to everything.
file(GLOB AFM_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(fuzz_targets)
foreach(src ${AFM_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE afm_core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${name})
endforeach()

# One target per data importer: io::read_force_file with the format forced (fuzz/import/),
# named fuzz_import_<format> (dashes as underscores), seeded from fuzz/seeds/import_<format>/
# and tests/data/. Built once the importers (src/io/force_curve.hpp) are there.
if(EXISTS ${CMAKE_SOURCE_DIR}/src/io/force_curve.hpp)
  foreach(spec "tab|.tab" "jpk-force|.jpk-force" "jpk-txt|.txt" "workshop|.csv" "ntmdt|.txt"
               "plain|.csv")
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 format)
    list(GET parts 1 extension)
    string(REPLACE "-" "_" id "${format}")
    set(name fuzz_import_${id})
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/import/fuzz_import.cpp)
    target_link_libraries(${name} PRIVATE afm_core)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE AFM_FUZZ_FORMAT="${format}"
                                               AFM_FUZZ_EXTENSION="${extension}")
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${name})
  endforeach()
endif()
