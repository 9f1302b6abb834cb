# The core: beads, units, config, registry, time loop. Plugins never link it;
# they reach it only through the js_host table.
file(GLOB JS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(FILTER JS_CORE_SOURCES EXCLUDE REGEX "/(main|comm_serial|comm_mpi)\\.c$")
if(JS_WITH_MPI)
  list(APPEND JS_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/comm_mpi.c)
else()
  list(APPEND JS_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/comm_serial.c)
endif()

add_library(jetspin_core STATIC ${JS_CORE_SOURCES})
# geometry.c's element loop vectorises only when sqrt need not set errno and
# a comparison need not keep its place for the FP exception flags; neither
# changes a result (no reassociation, no contraction: the same numbers).
set_source_files_properties(geometry.c PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
target_include_directories(jetspin_core PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(jetspin_core PRIVATE
  JS_PLUGIN_RELDIR_INSTALL="${JS_PLUGIN_RELDIR_INSTALL}")
# PIC: the plugin test kit (testkit/) is a shared library built from it.
set_target_properties(jetspin_core PROPERTIES C_VISIBILITY_PRESET hidden
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(jetspin_core PUBLIC PkgConfig::INIH GSL::gsl ${CMAKE_DL_LIBS} m)
if(JS_WITH_MPI)
  target_link_libraries(jetspin_core PUBLIC MPI::MPI_C)
endif()

add_executable(jetspin main.c)
target_link_libraries(jetspin PRIVATE jetspin_core)
set_target_properties(jetspin PROPERTIES C_VISIBILITY_PRESET hidden
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS jetspin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
