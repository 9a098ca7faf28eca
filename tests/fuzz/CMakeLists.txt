# One target per reader (fuzz_TARGET.cc). Two builds of each:
#  - always: replay_TARGET, the target with a plain main that feeds it every
#    file of tests/fuzz/corpus/TARGET (seeds and kept crashers) once; ctest
#    fuzz_replay:TARGET, label unit (and fuzz_replay_older:TARGET for the
#    old-format HDF5 files of tests/fuzz/older, which are not seeds);
#  - CEMDEM_FUZZ=ON (clang; scripts/fuzz): fuzz_TARGET, the libFuzzer
#    program. Every library of that build is compiled with
#    -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt),
#    so coverage and the sanitizers see the readers themselves.
set(CEMDEM_FUZZ_HDF5_DIRS ${CEMDEM_HDF5_INCLUDE_DIR} ${CEMDEM_MPI_INCLUDE_DIR})
if(CEMDEM_FUZZ)
  add_custom_target(cemdem_fuzzers)
endif()

function(cemdem_add_fuzz_target NAME)
  cmake_parse_arguments(F "HDF5" "" "LIBS" ${ARGN})
  set(programs replay_${NAME})
  add_executable(replay_${NAME} fuzz_${NAME}.cc replay_main.cc)
  add_test(NAME fuzz_replay:${NAME}
           COMMAND replay_${NAME} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${NAME})
  set_tests_properties(fuzz_replay:${NAME} PROPERTIES LABELS unit)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/older/${NAME})
    add_test(NAME fuzz_replay_older:${NAME}
             COMMAND replay_${NAME} ${CMAKE_CURRENT_SOURCE_DIR}/older/${NAME})
    set_tests_properties(fuzz_replay_older:${NAME} PROPERTIES LABELS unit)
  endif()
  if(CEMDEM_FUZZ)
    add_executable(fuzz_${NAME} fuzz_${NAME}.cc)
    target_link_options(fuzz_${NAME} PRIVATE -fsanitize=fuzzer)
    add_dependencies(cemdem_fuzzers fuzz_${NAME})
    list(APPEND programs fuzz_${NAME})
  endif()
  foreach(p ${programs})
    target_link_libraries(${p} PRIVATE cemdem_warnings ${F_LIBS})
    if(F_HDF5)
      target_include_directories(${p} SYSTEM PRIVATE ${CEMDEM_FUZZ_HDF5_DIRS})
      target_link_libraries(${p} PRIVATE ${CEMDEM_HDF5_LIBRARY})
    endif()
  endforeach()
endfunction()

cemdem_add_fuzz_target(parameters LIBS cemdem_app)
cemdem_add_fuzz_target(particle_file LIBS cemdem_dem)
cemdem_add_fuzz_target(lammps_data LIBS cemdem_dem)
cemdem_add_fuzz_target(checkpoint HDF5 LIBS cemdem_triaxial)
cemdem_add_fuzz_target(snapshots HDF5 LIBS cemdem_snapshot)
cemdem_add_fuzz_target(reference LIBS cemdem_gap)
