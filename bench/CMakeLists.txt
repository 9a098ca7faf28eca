# The benchmark: run_bench (apps/bench.cc) as a library the `cemdem` program
# links for `cemdem bench`, and a stand-alone driver `cemdem-bench`.
add_library(cemdem_bench STATIC ${PROJECT_SOURCE_DIR}/apps/bench.cc)
target_link_libraries(cemdem_bench PUBLIC cemdem_dem PRIVATE cemdem_warnings)

add_executable(cemdem-bench bench_main.cc)
target_link_libraries(cemdem-bench PRIVATE cemdem_bench cemdem_warnings)
