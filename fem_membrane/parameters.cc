// Parameters of the membrane, declared beside the code that uses them.
//
// The patterns are deliberately wide (any double, any integer): deal.II's own
// pattern-mismatch message spans several lines, while the CLI contract is one
// clear line naming the parameter. validate() does the range checks instead,
// and the documentation string of every entry states its unit and valid range.
#include "membrane.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cemdem::membrane {

namespace {
[[noreturn]] void bad(const std::string& name, double value, const std::string& rule) {
  std::ostringstream s;
  s << "invalid parameter 'Membrane/" << name << "' = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
}
} // namespace

void MembraneParameters::declare(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Membrane");
  prm.declare_entry("geometry", "cylinder", Selection("cylinder|annulus"),
                    "Reference surface: 'cylinder' (the sleeve) or 'annulus' (a flat ring in "
                    "z = 0 between 'inner radius' and 'radius', pure membrane, for tests).");
  prm.declare_entry("radius", "0.025", Double(),
                    "Reference radius of the cylinder, outer radius of the annulus [m], > 0.");
  prm.declare_entry("inner radius", "0", Double(),
                    "Inner radius of the annulus [m], in (0, radius); unused by the cylinder.");
  prm.declare_entry("height", "0.1", Double(), "Reference height of the cylinder [m], > 0.");
  prm.declare_entry("cells around", "64", Integer(),
                    "Number of cells around the circumference [-], multiple of 4, >= 12.");
  prm.declare_entry("cells along", "32", Integer(), "Number of cells along the axis [-], >= 2.");
  prm.declare_entry("element size", "0", Double(),
                    "Target element edge length [m], >= 0; if > 0 it sets the cell counts "
                    "(around rounded up to a multiple of 4).");
  prm.declare_entry("mesh distortion", "0", Double(),
                    "Random node shift as a fraction of the cell size [-], in [0, 0.3) "
                    "(for patch tests).");
  prm.declare_entry("material model", "neo-Hookean", Selection("neo-Hookean|St Venant-Kirchhoff"),
                    "Hyperelastic membrane law: neo-Hookean (compressible, default) or "
                    "St Venant-Kirchhoff.");
  prm.declare_entry("youngs modulus", "1.4e6", Double(), "Young's modulus E [Pa], > 0.");
  prm.declare_entry("poisson ratio", "0.49", Double(), "Poisson's ratio nu [-], in (-1, 0.5).");
  prm.declare_entry("thickness", "3e-4", Double(), "Natural (unstretched) thickness [m], > 0.");
  prm.declare_entry("density", "1000", Double(), "Mass density [kg/m^3], > 0.");
  prm.declare_entry("prestretch", "1", Double(),
                    "Isotropic in-plane prestretch of the mesh over the natural sheet [-], "
                    "in [1, 3].");
  prm.declare_entry("bending", "true", Bool(),
                    "Kirchhoff bending stiffness on (true) or pure membrane (false).");
  prm.declare_entry("damping", "0", Double(),
                    "Mass-proportional damping coefficient of the explicit solver [1/s], >= 0.");
  prm.declare_entry("time step safety", "0.9", Double(),
                    "Allowed fraction of the critical explicit time step [-], in (0, 1].");
  prm.leave_subsection();
}

void MembraneParameters::parse(const dealii::ParameterHandler& prm) {
  const std::vector<std::string> sec{"Membrane"};
  geometry = prm.get(sec, "geometry") == "annulus" ? Geometry::annulus : Geometry::cylinder;
  radius = prm.get_double(sec, "radius");
  inner_radius = prm.get_double(sec, "inner radius");
  height = prm.get_double(sec, "height");
  const long around = prm.get_integer(sec, "cells around");
  const long along = prm.get_integer(sec, "cells along");
  if (around < 1)
    bad("cells around", static_cast<double>(around), "must be a positive multiple of 4");
  if (along < 1)
    bad("cells along", static_cast<double>(along), "must be >= 2");
  cells_around = static_cast<unsigned int>(around);
  cells_along = static_cast<unsigned int>(along);
  element_size = prm.get_double(sec, "element size");
  mesh_distortion = prm.get_double(sec, "mesh distortion");
  model = prm.get(sec, "material model") == "neo-Hookean" ? MaterialModel::neo_hookean
                                                          : MaterialModel::st_venant_kirchhoff;
  youngs_modulus = prm.get_double(sec, "youngs modulus");
  poisson_ratio = prm.get_double(sec, "poisson ratio");
  thickness = prm.get_double(sec, "thickness");
  density = prm.get_double(sec, "density");
  prestretch = prm.get_double(sec, "prestretch");
  bending = prm.get_bool(sec, "bending");
  damping = prm.get_double(sec, "damping");
  time_step_safety = prm.get_double(sec, "time step safety");
  validate();
}

void MembraneParameters::validate() const {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!finite_positive(radius))
    bad("radius", radius, "must be > 0 m");
  if (!finite_positive(height))
    bad("height", height, "must be > 0 m");
  if (!finite_positive(youngs_modulus))
    bad("youngs modulus", youngs_modulus, "must be > 0 Pa");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    bad("poisson ratio", poisson_ratio, "must lie in (-1, 0.5)");
  if (!finite_positive(thickness))
    bad("thickness", thickness, "must be > 0 m");
  if (!finite_positive(density))
    bad("density", density, "must be > 0 kg/m^3");
  if (!(prestretch >= 1.0 && prestretch <= 3.0))
    bad("prestretch", prestretch, "must lie in [1, 3]");
  if (!(damping >= 0.0) || !std::isfinite(damping))
    bad("damping", damping, "must be >= 0 1/s");
  if (!(time_step_safety > 0.0 && time_step_safety <= 1.0))
    bad("time step safety", time_step_safety, "must lie in (0, 1]");
  if (!(mesh_distortion >= 0.0 && mesh_distortion < 0.3))
    bad("mesh distortion", mesh_distortion, "must lie in [0, 0.3)");
  if (!(element_size >= 0.0) || !std::isfinite(element_size))
    bad("element size", element_size, "must be >= 0 m");
  if (geometry == Geometry::annulus) {
    if (!(inner_radius > 0 && inner_radius < radius))
      bad("inner radius", inner_radius, "must lie in (0, radius) for an annulus");
    if (bending)
      bad("bending", 1, "must be false for an annulus (the bending stencil is the cylinder's)");
    if (element_size > 0)
      bad("element size", element_size, "an annulus takes 'cells around' and 'cells along'");
    if (cells_around < 12 || cells_around % 4 != 0)
      bad("cells around", cells_around, "need >= 12, multiple of 4");
    if (cells_along < 2)
      bad("cells along", cells_along, "need >= 2 cells from the inner to the outer edge");
    return;
  }
  // The mesh must represent the geometry: a 12-gon already misses the circle's
  // area by 4.5 %, and the bending stencil needs interior rows.
  unsigned int around = cells_around, along = cells_along;
  if (element_size > 0) {
    around = 4 * static_cast<unsigned int>(std::ceil(2 * M_PI * radius / element_size / 4));
    along = static_cast<unsigned int>(std::ceil(height / element_size));
    if (around < 12)
      bad("element size", element_size,
          "mesh too coarse: fewer than 12 cells around the circumference (need <= " +
              std::to_string(2 * M_PI * radius / 12) + " m)");
    if (along < 2)
      bad("element size", element_size, "mesh too coarse: fewer than 2 cells along the axis");
  }
  if (around < 12 || around % 4 != 0)
    bad("cells around", around,
        "mesh too coarse or not a multiple of 4 (need >= 12, multiple of 4)");
  if (along < 2)
    bad("cells along", along, "mesh too coarse: need >= 2 cells along the axis");
  const double aspect = (2 * M_PI * radius / around) / (height / along);
  if (aspect > 20 || aspect < 0.05)
    bad("cells along", along,
        "cell aspect ratio " + std::to_string(aspect) + " outside [0.05, 20]");
}

} // namespace cemdem::membrane
