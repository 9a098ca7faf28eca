#include "dem/energy_output.h"

#include <array>
#include <utility>

namespace cemdem {

namespace {
std::array<std::pair<const char*, double>, 10> terms(const EnergyBalance& e) {
  return {{{"kinetic_translational", e.kinetic_translational},
           {"kinetic_rotational", e.kinetic_rotational},
           {"strain_pairs", e.strain_pairs},
           {"strain_boundaries", e.strain_boundaries},
           {"dissipated_damping", e.dissipated_damping},
           {"dissipated_friction", e.dissipated_friction},
           {"released_bonds", e.released_bonds},
           {"work_boundaries", e.work_boundaries},
           {"work_gravity", e.work_gravity},
           {"energy_error", e.error()}}};
}
} // namespace

void write_energy_header(std::ostream& o) {
  const char* sep = "";
  for (const auto& [name, value] : terms({})) {
    o << sep << name;
    sep = ",";
  }
}

void write_energy_row(std::ostream& o, const EnergyBalance& e) {
  const char* sep = "";
  for (const auto& [name, value] : terms(e)) {
    o << sep << value;
    sep = ",";
  }
}

nlohmann::json energy_json(const EnergyBalance& e) {
  nlohmann::json j;
  for (const auto& [name, value] : terms(e))
    j[name] = value;
  return j;
}

} // namespace cemdem
