# Tests of the sim-to-real gap tool (gap/): observables on hand-built
# histories, the reference parser, the fit and evidence ranking on synthetic
# linear responses, and the blind twin diagnoses (regression).
cemdem_add_test(NAME test_gap_fit SOURCES test_fit.cc LIBS cemdem_gap LABEL unit)

# The named observables of a run (gap/observables.h) on hand-built curves and
# probe series, a run directory read back, and gap/README.md's table.
cemdem_add_test(NAME test_gap_observables SOURCES test_observables.cc LIBS cemdem_gap LABEL unit)
