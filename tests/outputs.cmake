# The visualisation outputs (extxyz, vtk, pdb, plot): golden first frames,
# the files read back with parsers other than jetspin's, the PNGs decoded.
# js_script_test comes from e2e.cmake, included before this file (glob
# order). The plot output needs gnuplot (scripts/setup-debian.sh installs
# gnuplot-nox).
js_script_test(outputs check_outputs.py)
# JS_REGEN_GOLDEN=1 (a deliberate manual rewrite of tests/golden/) compares
# nothing: the script then exits 77 and the test shows as skipped
set_tests_properties(outputs PROPERTIES SKIP_RETURN_CODE 77)
