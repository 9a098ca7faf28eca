# Unit tests of snapshot/ (snapshots.h5 written and read back), coupling/ (the FE sleeve)
# and the stacked walls and servo of triaxial/; expected forces from the Hertz formula in the test.
cemdem_add_test(NAME test_coupling
  SOURCES
    test_snapshots.cc
    test_fe_sleeve.cc
    test_fe_sleeve_threads.cc
    test_stacked_walls.cc
    test_servo.cc
  LIBS cemdem_triaxial
  LABEL unit)

# Checkpoints: the HDF5 state archive and exact resumption of a bonded packing.
# It writes damaged files through the HDF5 C API (the flavour snapshot/ links).
cemdem_add_test(NAME test_checkpoint SOURCES test_checkpoint.cc LIBS cemdem_triaxial LABEL unit)
target_include_directories(test_checkpoint SYSTEM PRIVATE ${CEMDEM_HDF5_INCLUDE_DIR}
                                                          ${CEMDEM_MPI_INCLUDE_DIR})
target_link_libraries(test_checkpoint PRIVATE ${CEMDEM_HDF5_LIBRARY})
# test_snapshots reads the strings of the files it writes (hdf5_strings.h).
target_include_directories(test_coupling SYSTEM PRIVATE ${CEMDEM_HDF5_INCLUDE_DIR}
                                                        ${CEMDEM_MPI_INCLUDE_DIR})
target_link_libraries(test_coupling PRIVATE ${CEMDEM_HDF5_LIBRARY})
