# The boundary-element field (plugins/forces/bem_*.h) against exact
# electrostatics, and the plugins bem_field and coulomb_images through the
# test kit (linked with the kit alone, which carries the core; the plugins
# come from ${JS_BINARY_DIR}/plugins).
add_executable(test_bem ${CMAKE_CURRENT_SOURCE_DIR}/test_bem.c)
target_link_libraries(test_bem PRIVATE jetspin_testkit GSL::gsl m)
target_include_directories(test_bem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_bem COMMAND test_bem)
set_tests_properties(test_bem PROPERTIES TIMEOUT 600
  ENVIRONMENT "JS_BINARY_DIR=${PROJECT_BINARY_DIR}")
foreach(p bem_field coulomb_images static_field)
  if(TARGET js_${p})
    add_dependencies(test_bem js_${p})
  endif()
endforeach()
