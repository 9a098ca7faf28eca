# Tests of the sim-to-real gap tool (gap/): observables on hand-built
# histories, the reference parser, the fit and evidence ranking on synthetic
# linear responses, and the blind twin diagnoses (regression).
cemdem_add_test(NAME test_gap_fit SOURCES test_fit.cc LIBS cemdem_gap LABEL unit)

# The named observables of a run (gap/observables.h) on hand-built curves and
# probe series, a run directory read back, and gap/README.md's table.
cemdem_add_test(NAME test_gap_observables SOURCES test_observables.cc LIBS cemdem_gap LABEL unit)

# The reference format and the row selections: files read as written,
# malformed ones refused with file, line and column.
cemdem_add_test(NAME test_gap_reference SOURCES test_reference.cc LIBS cemdem_gap LABEL unit)

# Blind twins on the ~640-grain specimen of tiny_campaign.prm: each hidden
# effect ranked first with its magnitude within ±20 %, a pair, and a null twin.
# The cases share one run cache (lock files let them run at once).
cemdem_add_test(NAME test_gap_twin SOURCES test_twin.cc LIBS nlohmann_json::nlohmann_json
                LABEL regression)
target_compile_definitions(test_gap_twin PRIVATE CEMDEM_BINARY="$<TARGET_FILE:cemdem>")
add_dependencies(test_gap_twin cemdem)

# The slow blind twin (label slow): the compliant membrane on the quick specimen.
cemdem_add_test(NAME test_gap_twin_slow SOURCES test_twin_slow.cc LIBS nlohmann_json::nlohmann_json
                LABEL slow)
target_compile_definitions(test_gap_twin_slow PRIVATE CEMDEM_BINARY="$<TARGET_FILE:cemdem>")
add_dependencies(test_gap_twin_slow cemdem)

# The run pool under `mpirun -np 2` (oversubscribed): the ranks share the runs.
cemdem_add_test(NAME test_gap_ranks SOURCES test_ranks.cc LIBS nlohmann_json::nlohmann_json
                LABEL regression)
target_compile_definitions(test_gap_ranks PRIVATE CEMDEM_BINARY="$<TARGET_FILE:cemdem>")
add_dependencies(test_gap_ranks cemdem)

# The verdicts of `cemdem gap fidelity` on constructed rows.
cemdem_add_test(NAME test_gap_fidelity SOURCES test_fidelity.cc LIBS cemdem_gap LABEL unit)
