cmake_minimum_required(VERSION 3.18)
project(jetspin VERSION 0.1.0 LANGUAGES C)

option(JETSPIN_MPI "Build with MPI (replicated data) when MPI is found" ON)
option(JETSPIN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(JETSPIN_NATIVE "Optimise for the host instruction set" OFF)
option(JETSPIN_TESTS "Build the test suite" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
find_package(GSL REQUIRED)

set(JS_WITH_MPI 0)
if(JETSPIN_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(JS_WITH_MPI 1)
  else()
    message(STATUS "MPI not found: building the serial jetspin")
  endif()
endif()

# Warnings are errors; no contraction of a*b+c so results do not depend on
# whether the compiler fuses them.
set(JS_WARN -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wno-unused-parameter)
add_compile_options(${JS_WARN} -ffp-contract=off)
if(JETSPIN_NATIVE)
  add_compile_options(-march=native)
endif()
if(JETSPIN_SANITIZE)
  # GCC's `undefined` leaves out float-cast-overflow, the UB the fuzzers
  # found in plugins (a double too large for the integer it is cast to)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

set(JS_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/jetspin/plugins)
# Where the binary finds its plugins, relative to itself: in the build tree
# plugins sit in build/plugins beside build/jetspin; installed, in
# <prefix>/lib/jetspin/plugins beside <prefix>/bin.
file(RELATIVE_PATH JS_PLUGIN_RELDIR_INSTALL
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${JS_PLUGIN_INSTALL_DIR})

configure_file(include/jetspin/version.h.in
               ${PROJECT_BINARY_DIR}/include/jetspin/version.h @ONLY)

add_subdirectory(core)
add_subdirectory(testkit)
add_subdirectory(plugins)

if(JETSPIN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY include/jetspin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/jetspin/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jetspin)
# Plugin SDK: jetspin.pc and the CMake package (find_package(jetspin),
# jetspin_add_plugin); see docs/writing-plugins.md.
include(cmake/jetspin-package.cmake)
