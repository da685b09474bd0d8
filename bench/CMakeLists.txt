# Benchmarks (not tests): whole force curves timed on the machine they run on.
# The solvers come from sim::make_solver (afm_core), exactly as `afmshell curve` builds them.
add_executable(bench_curve bench_curve.cpp)
target_link_libraries(bench_curve PRIVATE afm_core)
target_compile_definitions(bench_curve PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Micro-benchmark of the membrane tensions (written out, and from the energy by dual numbers) and
# of the shooting right-hand side (issue 10, item 3).
add_executable(bench_membrane_laws bench_membrane_laws.cpp)
target_link_libraries(bench_membrane_laws PRIVATE afm_core)
target_compile_definitions(bench_membrane_laws PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The full-model fit (issue 11 item 4): a two-parameter fit of a 100-point lipid curve.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE afm_core)
target_compile_definitions(bench_fit PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The CVODES integrator's Newton work on one case, and its curve for before/after comparisons.
add_executable(bench_cvodes bench_cvodes.cpp)
target_link_libraries(bench_cvodes PRIVATE afm_core)
target_compile_definitions(bench_cvodes PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Where one sweep point's CPU time goes (approach vs contact branch), issue 14 (docs/sweeps.md).
add_executable(bench_sweep_point bench_sweep_point.cpp)
target_link_libraries(bench_sweep_point PRIVATE afm_core)
target_compile_definitions(bench_sweep_point PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
