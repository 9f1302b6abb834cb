# The multiple-time-step Coulomb plugin coulomb_mts against the plain sum of
# tests/coulomb_oracle.h, through the mock host (dlopens the plugin from
# ${JS_BINARY_DIR}/plugins, so building the test builds it first).
js_unit_test(test_coulomb_mts)
if(TARGET js_coulomb_mts)
  add_dependencies(test_coulomb_mts js_coulomb_mts)
endif()
set_tests_properties(test_coulomb_mts PROPERTIES TIMEOUT 60)
