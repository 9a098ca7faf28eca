# The sim-to-real gap tool (`cemdem gap`): observables of a run, reference
# data, campaigns of runs, the fit of unmodelled effects and the report.
# No deal.II: campaign files are read through dem/parameters.h.
file(GLOB CEMDEM_GAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(CEMDEM_GAP_SOURCES)
  add_library(cemdem_gap STATIC ${CEMDEM_GAP_SOURCES})
  target_include_directories(cemdem_gap PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(cemdem_gap PUBLIC cemdem_dem nlohmann_json::nlohmann_json
                                   PRIVATE cemdem_warnings)
endif()
