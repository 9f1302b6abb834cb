# jetspin-package.cmake - what `cmake --install` adds for plugin authors
# beyond the binary, the built-in plugins and the headers: pkg-config files
# (<libdir>/pkgconfig/jetspin.pc, and jetspin-testkit.pc for the plugin test
# kit libjetspin_testkit) and a CMake package
# (<libdir>/cmake/jetspin/jetspinConfig.cmake + jetspinConfigVersion.cmake)
# with the helper jetspin_add_plugin(). Both are right for the prefix given
# at install time (`cmake --install build --prefix P`), not only for the
# CMAKE_INSTALL_PREFIX of the configure step. Included by the top-level
# CMakeLists.txt after the version header has been configured.
include(CMakePackageConfigHelpers)

# The plugin ABI, from the generated header that plugins compile against.
file(STRINGS ${PROJECT_BINARY_DIR}/include/jetspin/version.h _js_abi
     REGEX "^#define JS_ABI_(MAJOR|MINOR) [0-9]+")
foreach(_l ${_js_abi})
  if(_l MATCHES "^#define JS_ABI_(MAJOR|MINOR) ([0-9]+)")
    set(JS_ABI_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()
if(NOT DEFINED JS_ABI_MAJOR OR NOT DEFINED JS_ABI_MINOR)
  message(FATAL_ERROR "cannot read JS_ABI_MAJOR/MINOR from version.h")
endif()

set(JS_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jetspin)
set(JS_PC_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: relocatable (paths relative to the installed file).
set(JS_TESTKIT_FILE
    ${CMAKE_SHARED_LIBRARY_PREFIX}jetspin_testkit${CMAKE_SHARED_LIBRARY_SUFFIX})
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/jetspinConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/jetspinConfig.cmake
  INSTALL_DESTINATION ${JS_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR
            CMAKE_INSTALL_LIBDIR JS_PLUGIN_INSTALL_DIR)
# Same major release = same plugin SDK; the loader itself checks the ABI.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/cmake/jetspinConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/jetspinConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/jetspinConfigVersion.cmake
        DESTINATION ${JS_CMAKE_INSTALL_DIR})

# pkg-config: the prefix is only known at install time (--prefix), so the
# file is written then, from a template configured now with a placeholder.
set(JS_PC_PREFIX "@JS_PC_PREFIX@")
foreach(_js_pc jetspin jetspin-testkit)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${_js_pc}.pc.in
                 ${PROJECT_BINARY_DIR}/cmake/${_js_pc}.pc.in @ONLY)
  install(CODE "
    set(JS_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
    configure_file(\"${PROJECT_BINARY_DIR}/cmake/${_js_pc}.pc.in\"
                   \"${PROJECT_BINARY_DIR}/cmake/install/${_js_pc}.pc\" @ONLY)
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${JS_PC_INSTALL_DIR}\"
         TYPE FILE FILES \"${PROJECT_BINARY_DIR}/cmake/install/${_js_pc}.pc\")
  ")
endforeach()
