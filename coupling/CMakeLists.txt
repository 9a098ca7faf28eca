# The triaxial cell: the lateral boundary interface and its implementations,
# the platens and servo, the stages and measurements, the triaxial scenario.
add_library(cemdem_coupling STATIC
  stacked_walls.cc
  triaxial_cell.cc
  specimen.cc
  measurements.cc
  stages.cc
  triaxial_output.cc
  triaxial_case.cc
)
target_include_directories(cemdem_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cemdem_coupling PUBLIC cemdem_dem PRIVATE cemdem_warnings)
