# Every .c file under plugins/<kind>/ is one plugin module, loaded with
# dlopen from build/plugins (or <prefix>/lib/jetspin/plugins once installed).
function(js_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
  target_include_directories(${name} PRIVATE
    ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(${name} PRIVATE m)
  install(TARGETS ${name} LIBRARY DESTINATION ${JS_PLUGIN_INSTALL_DIR})
endfunction()

foreach(kind forces integrators remeshers nozzles collectors outputs)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*.c)
  foreach(src ${srcs})
    get_filename_component(base ${src} NAME_WE)
    js_add_plugin(js_${base} ${src})
    if(base MATCHES "^(gsl_|akima|bem_)")
      target_link_libraries(js_${base} PRIVATE GSL::gsl)
    endif()
    # evaporation's rate loops and bem_field's table look-up: sqrt without
    # errno and selects without traps let the compiler vectorise them
    # (IEEE operations, same values)
    if(base MATCHES "^(evaporation|bem_field)$")
      target_compile_options(js_${base} PRIVATE -fno-math-errno
        -fno-trapping-math)
    endif()
  endforeach()
endforeach()
