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
