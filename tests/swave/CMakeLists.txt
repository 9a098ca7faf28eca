# Shear-wave probe (issue 7): wave speeds of Hertz lattices and chains from the
# contact stiffnesses, the travel-time pickers and the power-law fit on signals
# with known answers.
cemdem_add_test(NAME test_swave
  SOURCES
    test_lattice.cc
    test_travel_time.cc
  LIBS cemdem_coupling
  LABEL unit)
