# The bonded DEM core. Knows nothing of deal.II: it builds in seconds.
add_library(cemdem_dem STATIC
  material.cc
  particles.cc
  neighbor_search.cc
  pair_interaction.cc
  hertz_mindlin_law.cc
  plane_wall.cc
  simulation.cc
)
target_include_directories(cemdem_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cemdem_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE cemdem_warnings)
target_compile_options(cemdem_dem PRIVATE -march=x86-64-v2)
