# Unit tests of the optional physical effects (dem/effects/): each effect on
# its own against a closed form, the registry, and determinism and restart
# with effects on. Expected numbers are computed in the tests.
cemdem_add_test(NAME test_effects
  SOURCES
    test_registry.cc
    test_cement_stiffness.cc
    test_cement_friction.cc
    test_rolling_resistance.cc
    test_bond_scatter.cc
    test_effects_threads.cc
  LIBS cemdem_dem
  LABEL unit)
