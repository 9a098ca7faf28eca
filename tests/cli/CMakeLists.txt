# The program as a user meets it: bad input is refused with one clear line,
# and the example cases reproduce their analytic answers; `cemdem compare` on
# two tiny runs (compare/*.prm); the OpenMP wait policy it runs with.
cemdem_add_test(NAME test_cli SOURCES test_bad_input.cc test_examples.cc test_compare.cc
                             test_wait_policy.cc
                LIBS nlohmann_json::nlohmann_json LABEL unit)
target_compile_definitions(test_cli PRIVATE CEMDEM_BINARY="$<TARGET_FILE:cemdem>")
add_dependencies(test_cli cemdem)
