# Tests of the sim-to-real gap tool (gap/): observables on hand-built
# histories, the reference parser, the fit and evidence ranking on synthetic
# linear responses, and the blind twin diagnoses (regression / slow).
cemdem_add_test(NAME test_gap_fit SOURCES test_fit.cc LIBS cemdem_gap LABEL unit)
