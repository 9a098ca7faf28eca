# Unit tests of the law registry (dem/laws/) and of the linear spring-dashpot
# law against its closed forms, computed in the tests.
cemdem_add_test(NAME test_laws
  SOURCES
    test_law_registry.cc
    test_linear_spring_dashpot.cc
    test_boundary_laws.cc
  LIBS cemdem_dem
  LABEL unit)
