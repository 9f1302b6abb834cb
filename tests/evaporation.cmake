# The evaporation force and the derive mechanism of ABI 2.1 (test kit), and
# the end-to-end conservation, floor and restart checks of a drying jet.
add_executable(test_evaporation ${CMAKE_CURRENT_SOURCE_DIR}/test_evaporation.c)
target_link_libraries(test_evaporation PRIVATE jetspin_testkit m)
target_include_directories(test_evaporation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_evaporation COMMAND test_evaporation)
set_tests_properties(test_evaporation PROPERTIES
  ENVIRONMENT "JS_BINARY_DIR=${PROJECT_BINARY_DIR}")
add_dependencies(test_evaporation js_evaporation js_viscoelastic)
js_script_test(evaporation check_evaporation.py)
js_script_test(particles check_particles.py)
