# The triaxial application: the cell (platens, servo, stacked walls), the
# specimen, the stages and their run, measurements, outputs, shear-wave
# probes and their travel times and power-law fit, checkpoints and restore
# points, and the case (triaxial_case.h) that `cemdem run` calls.
add_library(cemdem_triaxial STATIC
  stacked_walls.cc
  triaxial_cell.cc
  specimen.cc
  measurements.cc
  stages.cc
  strain_gauge.cc
  triaxial_run.cc
  stage_runner.cc
  triaxial_output.cc
  triaxial_case.cc
  run_checkpoint.cc
  restore_point.cc
  probe_system.cc
  travel_time.cc
  power_law_fit.cc
  swave_probe.cc
  swave_stage.cc
  swave_static.cc
  swave_output.cc
)
target_include_directories(cemdem_triaxial PUBLIC ${PROJECT_SOURCE_DIR})
# summary.json's curve numbers come from gap/curve_metrics (the one definition
# `cemdem compare` and the gap tool use too); a library of its own, defined in
# gap/, depending on dem only.
target_link_libraries(cemdem_triaxial PUBLIC cemdem_coupling cemdem_snapshot cemdem_dem
                                             cemdem_fem_membrane
                                      PRIVATE cemdem_curve_metrics cemdem_warnings)
