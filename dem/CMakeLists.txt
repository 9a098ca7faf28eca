# The bonded DEM core. Knows nothing of deal.II: it builds in seconds.
add_library(cemdem_dem STATIC
  material.cc
  particles.cc
  neighbor_search.cc
  pair_interaction.cc
  hertz_mindlin_law.cc
  boundary_contacts.cc
  plane_wall.cc
  simulation.cc
  exact_sum.cc
  restitution.cc
  lammps_data.cc
  packing.cc
  atomic_file.cc
  interrupt.cc
  gnuplot.cc
  particle_file.cc
  deep_overlap.cc
  vtk_output.cc
  grain_series.cc
  progress.cc
  particle_file_case.cc
  energy_output.cc
  parallel_bond.cc
  bonded_law.cc
  bonded_law_effects.cc
  bond_installation.cc
  selected_rows.cc
  state_archive.cc
  effects/effect.cc
  effects/registry.cc
  effects/cement_contact_stiffness.cc
  effects/cement_friction.cc
  effects/rolling_resistance.cc
  effects/bond_strength_scatter.cc
  effects/compliant_membrane.cc
  effects/bond_moment_relief.cc
  effects/generation_friction.cc
  laws/registry.cc
  laws/hertz_mindlin.cc
  laws/linear_spring_dashpot.cc
  laws/parallel_bond.cc
)
target_include_directories(cemdem_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cemdem_dem PUBLIC cemdem_base OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                                  PRIVATE cemdem_warnings)
target_compile_options(cemdem_dem PRIVATE -march=x86-64-v2)
