# An out-of-tree jetspin force plugin, built against an installed jetspin:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<jetspin prefix>
#   cmake --build build
# gives build/cross_wind.so.
cmake_minimum_required(VERSION 3.18)
project(cross_wind VERSION 1.0 LANGUAGES C)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(jetspin 0.1 REQUIRED)
message(STATUS "jetspin ${jetspin_VERSION}, plugin ABI "
               "${JETSPIN_ABI_MAJOR}.${JETSPIN_ABI_MINOR}: ${JETSPIN_INCLUDE_DIR}")

jetspin_add_plugin(cross_wind cross_wind.c)
target_compile_options(cross_wind PRIVATE -Wall -Wextra)

# The unit test: jetspin's plugin test kit (jetspin::testkit, installed
# with jetspin) loads the module and drives it as the core would
# (`ctest --test-dir build`, or `cd build && ctest`).
option(CROSS_WIND_TESTS "Build the unit test of the plugin" ON)
if(CROSS_WIND_TESTS)
  enable_testing()
  add_executable(test_cross_wind test_cross_wind.c)
  target_link_libraries(test_cross_wind PRIVATE jetspin::testkit m)
  target_compile_options(test_cross_wind PRIVATE -Wall -Wextra)
  add_test(NAME cross_wind COMMAND test_cross_wind $<TARGET_FILE:cross_wind>)
endif()

# Optional: `cmake --install build` puts the plugin beside the built-in
# ones, where jetspin finds it without `load =` or JETSPIN_PLUGIN_PATH.
# JETSPIN_PLUGIN_DIR is absolute (inside jetspin's prefix); an installation
# into a prefix of your own would use a path of your own here.
install(TARGETS cross_wind LIBRARY DESTINATION ${JETSPIN_PLUGIN_DIR})
