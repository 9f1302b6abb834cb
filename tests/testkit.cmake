# The plugin test kit (testkit/, jetspin/testkit.h) on the built-in forces.
# Linked with the kit alone (it carries the core), like a plugin's own
# unit test; the plugins come from ${JS_BINARY_DIR}/plugins.
add_executable(test_testkit ${CMAKE_CURRENT_SOURCE_DIR}/test_testkit.c)
target_link_libraries(test_testkit PRIVATE jetspin_testkit m)
target_include_directories(test_testkit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_testkit COMMAND test_testkit)
set_tests_properties(test_testkit PROPERTIES
  ENVIRONMENT "JS_BINARY_DIR=${PROJECT_BINARY_DIR}")
foreach(p gravity surface_tension coulomb_direct coulomb_mts airdrag lift noise)
  if(TARGET js_${p})
    add_dependencies(test_testkit js_${p})
  endif()
endforeach()

# The collectors' geometry and deposition record (drum, moving_plane,
# plane) through the kit.
add_executable(test_collectors ${CMAKE_CURRENT_SOURCE_DIR}/test_collectors.c)
target_link_libraries(test_collectors PRIVATE jetspin_testkit m)
target_include_directories(test_collectors PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_collectors COMMAND test_collectors)
set_tests_properties(test_collectors PROPERTIES
  ENVIRONMENT "JS_BINARY_DIR=${PROJECT_BINARY_DIR}")
foreach(p drum moving_plane plane)
  add_dependencies(test_collectors js_${p})
endforeach()
