# The `cemdem` program. Only deal_parameters.cc includes deal.II (its
# ParameterHandler); the rest builds against the DEM core and coupling.
add_library(cemdem_app STATIC deal_parameters.cc scenarios.cc)
target_include_directories(cemdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cemdem_app PUBLIC cemdem_dem cemdem_coupling cemdem_fem_membrane
                                        nlohmann_json::nlohmann_json
                                 PRIVATE cemdem_dealii cemdem_warnings)

add_executable(cemdem main.cc)
target_link_libraries(cemdem PRIVATE cemdem_app cemdem_bench cemdem_analysis CLI11::CLI11
                                     cemdem_warnings)
