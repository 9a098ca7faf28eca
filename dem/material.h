#pragma once
// Grain and wall materials, and the effective properties of a pair of them.

#include <cstdint>
#include <string>
#include <vector>

namespace cemdem {

struct Material {
  std::string name = "grain";
  double shear_modulus = 2.9e9;  // G [Pa]
  double poisson_ratio = 0.31;   // nu [-]
  double density = 2650.0;       // rho [kg/m^3]
  double friction = 0.31;        // Coulomb coefficient mu [-]
  double damping_normal = 0.0;   // beta_n: fraction of critical damping of the normal dashpot [-]
  double damping_shear = 0.0;    // beta_s: same for the shear dashpot [-]

  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson_ratio); }
};

// Hertz–Mindlin constants of a pair of materials.
//
// For two bodies of one material, E* = G/(1-nu) and G* = G/(2(2-nu)), and with
// R* = R~/2 the laws below are term by term the PFC form of DESIGN.md:
// k_n = (4/3) E* sqrt(R* U) = 2G sqrt(2R~)/(3(1-nu)) sqrt(U) and
// k_s = 8 G* sqrt(R* U) = 2 (3G^2(1-nu)R~)^(1/3)/(2-nu) F_n^(1/3).
// Writing them with E*, G* extends them to unlike materials and to walls.
struct PairMaterial {
  double e_star = 0;  // effective Young's modulus [Pa]
  double g_star = 0;  // effective shear modulus [Pa]
  double friction = 0;
  double damping_normal = 0;
  double damping_shear = 0;
};

PairMaterial mix(const Material& a, const Material& b);

class MaterialTable {
public:
  std::uint16_t add(const Material& m);
  const Material& operator[](std::uint16_t i) const { return materials_[i]; }
  std::size_t size() const { return materials_.size(); }
  // Replaces material i (e.g. lower friction while a specimen is generated).
  void set(std::uint16_t i, const Material& m) {
    materials_[i] = m;
    rebuild_pairs();
  }
  const PairMaterial& pair(std::uint16_t a, std::uint16_t b) const {
    return pairs_[static_cast<std::size_t>(a) * materials_.size() + b];
  }

private:
  void rebuild_pairs();
  std::vector<Material> materials_;
  std::vector<PairMaterial> pairs_;
};

} // namespace cemdem

namespace cemdem {
class ParameterSet;

// Declares a material's parameters in the current subsection, with `defaults`
// as default values, and reads them back.
void declare_material_parameters(ParameterSet& prm, const Material& defaults);
Material parse_material_parameters(ParameterSet& prm, const std::string& name);
} // namespace cemdem

namespace cemdem {
// Subsections "Grain material" (material 0) and "Wall material" (material 1),
// defaulting to Table 1 of the reference study.
void declare_material_sections(ParameterSet& prm);
} // namespace cemdem
