# The triaxial specimen's generation on its own.
cemdem_add_test(NAME test_specimen SOURCES test_specimen.cc LIBS cemdem_triaxial)
