# MPI domain decomposition of the particles-from-file and triaxial scenarios. The only
# folder that calls MPI: the serial core (dem/) knows it through
# StepExchange (dem/simulation.h) and the ghost flags of its particles.
add_library(cemdem_distributed STATIC
  communicator.cc
  decomposition.cc
  exchange.cc
  migration.cc
  assemble.cc
  history_record.cc
  id_order.cc
  bond_installation.cc
  pieces.cc
  probe_system.cc
  checkpoint_part.cc
  file_case.cc
  triaxial_case.cc)
target_include_directories(cemdem_distributed PUBLIC ${PROJECT_SOURCE_DIR})
# triaxial/ for the checkpoint's case identity (run_checkpoint.h).
target_link_libraries(cemdem_distributed PUBLIC cemdem_dem cemdem_snapshot cemdem_triaxial MPI::MPI_CXX
                                         PRIVATE cemdem_warnings)
