# End-to-end tests: Python scripts that run the jetspin binary on a case and
# compare what it wrote with reference data or with what a rule says.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

function(js_script_test name script)
  add_test(NAME ${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "JS_SOURCE_DIR=${PROJECT_SOURCE_DIR};JS_BINARY_DIR=${PROJECT_BINARY_DIR};JS_CC=${CMAKE_C_COMPILER}"
    TIMEOUT 600)
endfunction()

js_script_test(case1_reference check_case1.py)
js_script_test(case1_orders check_orders.py)
js_script_test(config_errors check_config_errors.py)
js_script_test(out_of_tree_plugin check_oot_plugin.py)
js_script_test(bead_state check_bead_state.py)
js_script_test(plugin_errors check_plugin_errors.py)
js_script_test(cli check_cli.py)
js_script_test(terminal check_terminal.py)
js_script_test(legacy_profile check_profile.py)
js_script_test(lp_average check_lp_average.py)
js_script_test(events_predicted check_events_predicted.py)
js_script_test(gsl_held check_gsl_held.py)
js_script_test(options check_options.py)
js_script_test(options_tension_only check_tension_drag.py tension)
js_script_test(options_drag_direction check_tension_drag.py drag)
js_script_test(options_insertion_manual check_insertion_manual.py)
js_script_test(plot_stats check_plot_stats.py)
js_script_test(case2_log check_case2.py)
js_script_test(case2_prefix check_case2.py 0.1)
js_script_test(case3_log check_case3.py)
js_script_test(restart check_restart.py)
# in three parts, so that the two without MPI share the cores with the
# other tests (58 s alone on a Zen 3 as one test)
js_script_test(restart_exact check_restart_exact.py case5 case4)
js_script_test(restart_exact_demo check_restart_exact.py demo adaptive rules)
js_script_test(restart_exact_mpi check_restart_exact.py mpi)
js_script_test(convert check_convert.py)
js_script_test(sweep check_sweep.py)
set_tests_properties(sweep PROPERTIES RUN_SERIAL TRUE)
js_script_test(stability check_stability.py)
js_script_test(field_lorentz check_field_lorentz.py)
js_script_test(job_time check_job_time.py)
# wall-clock limits: alone, so that other tests do not stretch its jobs
set_tests_properties(job_time PROPERTIES RUN_SERIAL TRUE LABELS heavy)
js_script_test(compare check_compare.py)
js_script_test(ensemble check_ensemble.py)
set_tests_properties(case3_log PROPERTIES LABELS heavy)
# 0.22 s of case 2 (2.2e7 RK4 stages): 207 s in the release build on a Zen 3
# under light load, over the 600 s limit under ASan. `long` tests are the
# long reference runs: bench/reference/run.sh runs them, scripts/test.sh does
# not (case2_prefix, the same comparison to 0.1 s, is in the default suite).
set_tests_properties(case2_log PROPERTIES LABELS long)
# `heavy`: long loops of code the other tests already cover, run by the
# release pass and skipped by the sanitizer pass (which is 3-5x slower)
set_tests_properties(case1_reference case2_prefix PROPERTIES LABELS heavy)
# 2-rank runs waiting on each other: alone, so that a loaded machine does
# not stretch them (and the sanitizer pass, which skips `heavy`, keeps the
# suite inside its time)
set_tests_properties(restart_exact restart_exact_demo PROPERTIES LABELS heavy)
set_tests_properties(restart_exact_mpi PROPERTIES LABELS heavy RUN_SERIAL TRUE)
if(JS_WITH_MPI)
  js_script_test(mpi_ranks check_mpi.py)
  # MPI ranks that busy-wait starve when another test shares the cores:
  # run these alone, and give three ranks on two cores time
  set_tests_properties(mpi_ranks PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
endif()

# Deliberately broken plugins for the loader's error paths. They are built
# like any plugin but kept out of the plugin folder.
foreach(bad bad_abi abi1 no_entry missing_symbol dup_name bad_ops forbidden
    units_probe)
  add_library(tp_${bad} MODULE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${bad}.c)
  set_target_properties(tp_${bad} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/badplugins)
  target_include_directories(tp_${bad} PRIVATE
    ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
endforeach()
# A module that references a symbol nothing defines must link anyway.
target_link_options(tp_missing_symbol PRIVATE -Wl,--allow-shlib-undefined)

# The output files in the readers people use (ASE, MDAnalysis, Open Babel);
# skipped (exit 77) where a reader is not installed.
foreach(reader ase mdanalysis openbabel)
  js_script_test(reader_${reader} check_readers.py ${reader})
  set_tests_properties(reader_${reader} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
js_script_test(nozzle_array check_nozzle_array.py)
js_script_test(multijet check_multijet.py)
js_script_test(multijet_outputs check_multijet_out.py)
js_script_test(runaway check_runaway.py)
js_script_test(multijet_mirror check_multijet_mirror.py)
# 5 ms of two jets in both summation orders (34 s release, 169 s under ASan)
# and the run-away stops (14 s, 66 s): heavy. hard_cases still takes the
# run-away stop under the sanitizers (high-charge-3d).
set_tests_properties(multijet_mirror runaway PROPERTIES LABELS heavy)
# needles 0.5 cm apart: the shielded outer jets stop the run, a doubled
# potential runs on (two runs to 7 ms of three jets: heavy)
js_script_test(multijet_crowded check_multijet_crowded.py)
set_tests_properties(multijet_crowded PROPERTIES LABELS heavy)
js_script_test(format check_format.py)
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)
