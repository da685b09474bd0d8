# Programs that regenerate validation tables (run by hand or by validation/ scripts).
add_executable(reissner_table reissner_table.cpp)
target_link_libraries(reissner_table PRIVATE afm_core)

# The paper reproduction (issue 5) as a test: reproduce.py --check on the cases that finish in
# seconds; it fails when a pinned number of validation/expected.json moves beyond its tolerance
# (or a case takes more than 120 s). Debian's python3 on purpose (python3-matplotlib,
# python3-numpy); a pyenv python3 on PATH may lack them. Outputs go to the build tree.
# Not listed: pla_fig10_R5 (~90-190 s), definity_manufacturer (~40-320 s) and the two
# film-sensitivity cases (~15 s each); the full reproduce.py run checks them (docs/reproduction.md
# gives the times of the last run). Like the full report, the test runs odeint; definity_fig7 is
# also run with CVODES and the two curves compared. bisphere_fig5b_prestress runs a 6-point
# prestretch sweep before its curve (~18 s CPU in all).
set(AFM_VALIDATION_PYTHON /usr/bin/python3 CACHE FILEPATH "python3 with matplotlib and numpy, for validation/")
set(AFM_REPRODUCE_FAST_CASES
    pahpss_fig4 bisphere_table1a bisphere_table1b bisphere_fig5b_prestress definity_fig7 lipid_abousaleh_fig9
    mf_fig11_mercade mf_fig11_eqn17 pla_fig10_R2 tabletennis_fig6
    teaching_reissner teaching_pogorelov teaching_cubic tabletennis_fig6_gas lipid_abousaleh_fig9_pa2p3)
if(AFM_BUILD_TESTS)
  if(EXISTS ${AFM_VALIDATION_PYTHON})
    add_test(NAME reproduce_fast_cases
      COMMAND ${AFM_VALIDATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reproduce.py --check --timeout-fails
              --jobs 2 --timeout 120 --integrator odeint --binary $<TARGET_FILE:afmshell>
              --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce-fast
              --only ${AFM_REPRODUCE_FAST_CASES})
    set_tests_properties(reproduce_fast_cases PROPERTIES LABELS slow TIMEOUT 600)
  else()
    message(STATUS "validation: ${AFM_VALIDATION_PYTHON} not found, reproduce_fast_cases test not added")
  endif()
endif()

# The FEM's mesh-refinement study (docs/validation.md, "FEM mesh refinement at fixed Delta_C").
add_executable(mesh_refinement mesh_refinement.cpp)
target_link_libraries(mesh_refinement PRIVATE afm_core)
target_compile_definitions(mesh_refinement PRIVATE AFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
