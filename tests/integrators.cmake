# Integrator plugins platen, euler_maruyama, bs32, dp54, he21 and gsl_odeiv2 on
# synthetic systems (strong order, tolerance proportionality, rejections).
# The test dlopens the plugins (and heun, for the noise-free limit) from
# ${JS_BINARY_DIR}/plugins, so building it builds them first.
js_unit_test(test_integrators)
foreach(p platen euler_maruyama bs32 dp54 he21 gsl_odeiv2 heun)
  if(TARGET js_${p})
    add_dependencies(test_integrators js_${p})
  endif()
endforeach()
