# Unit tests of snapshot/ (snapshots.h5 written and read back), coupling/ (the FE shell)
# and the stacked walls and servo of triaxial/; expected forces from the Hertz formula in the test.
cemdem_add_test(NAME test_coupling
  SOURCES
    test_snapshots.cc
    test_fe_shell.cc
    test_fe_shell_threads.cc
    test_stacked_walls.cc
    test_servo.cc
  LIBS cemdem_triaxial
  LABEL unit)

# Checkpoints: the HDF5 state archive and exact resumption of a bonded packing.
cemdem_add_test(NAME test_checkpoint SOURCES test_checkpoint.cc LIBS cemdem_triaxial LABEL unit)
