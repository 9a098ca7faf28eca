# Catch2 v2 tests. Every test executable shares one runner main (its own TU,
# compiled once) and is split into ctest tests by catch_discover_tests.
list(APPEND CMAKE_MODULE_PATH ${Catch2_DIR})
include(Catch)

add_library(cemdem_catch_main OBJECT catch_main.cc)
target_link_libraries(cemdem_catch_main PUBLIC Catch2::Catch2)
# Where each test case's scratch directory goes (catch_main.cc).
target_compile_definitions(cemdem_catch_main
                           PRIVATE CEMDEM_TEST_SCRATCH="${CMAKE_BINARY_DIR}/test-scratch")

# cemdem_add_test(NAME <exe> SOURCES <files> LIBS <targets> LABEL <unit|regression|slow>)
function(cemdem_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${T_NAME} ${T_SOURCES} $<TARGET_OBJECTS:cemdem_catch_main>)
  target_link_libraries(${T_NAME} PRIVATE Catch2::Catch2 cemdem_warnings ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE CEMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The header-only parts of base/ (tests/cli/run_cemdem.h reads files with
  # base/text.h) also for tests that link no library.
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}:" PROPERTIES LABELS ${T_LABEL})
endfunction()

add_subdirectory(dem)
add_subdirectory(dem_bonds)
add_subdirectory(dem_effects)
add_subdirectory(dem_laws)
add_subdirectory(fem_membrane)
add_subdirectory(cli)
add_subdirectory(coupling)
add_subdirectory(analysis)
add_subdirectory(compare)
add_subdirectory(regression)
add_subdirectory(swave)
add_subdirectory(triaxial)
add_subdirectory(gap)
add_subdirectory(fuzz)
add_subdirectory(distributed)
