# `cemdem compare` on synthetic runs with closed-form answers.
cemdem_add_test(NAME test_compare SOURCES test_compare.cc LIBS cemdem_compare LABEL unit)
