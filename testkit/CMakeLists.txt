# The plugin test kit (include/jetspin/testkit.h): a shared library that
# carries the core, so that a plugin's unit test links one library and gets
# the core's units, registry, parameter checks, host table and evaluations.
# Installed with the SDK as <libdir>/libjetspin_testkit.so (CMake target
# jetspin::testkit, pkg-config jetspin-testkit). The core's symbols stay
# hidden inside it; only the js_tk_* functions are exported.
add_library(jetspin_testkit SHARED testkit.c)
target_link_libraries(jetspin_testkit PRIVATE jetspin_core)
target_include_directories(jetspin_testkit PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
set_target_properties(jetspin_testkit PROPERTIES C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_link_options(jetspin_testkit PRIVATE -Wl,--no-undefined)
install(TARGETS jetspin_testkit LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
