# Benchmarks (not tests): whole force curves timed on the machine they run on.
# solver_factory.cpp is compiled in so that the benchmark builds its solvers exactly as
# `afmshell curve` does (it needs nothing of the command line).
add_executable(bench_curve bench_curve.cpp ${CMAKE_SOURCE_DIR}/src/app/solver_factory.cpp)
target_link_libraries(bench_curve PRIVATE afm_core)
target_compile_definitions(bench_curve PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
