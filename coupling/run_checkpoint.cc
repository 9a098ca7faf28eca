#include "coupling/run_checkpoint.h"

#include "coupling/hdf5_archive.h"
#include "coupling/triaxial_cell.h"
#include "dem/error.h"
#include "dem/parameters.h"
#include "dem/simulation.h"

#include <cmath>
#include <sstream>

namespace cemdem {

void declare_checkpoint_parameters(ParameterSet& prm) {
  Subsection s(prm, "Checkpoint");
  prm.declare_integer("interval", 0, 0, 2000000000,
                      "Simulation steps between checkpoints DIR/checkpoint.h5 [-] (each one "
                      "replaces the previous atomically); 0: only at the end of the run, on "
                      "SIGINT or SIGTERM and, when the run goes unstable, its last good state. "
                      "Restart with 'cemdem run CASE.prm --restart DIR/checkpoint.h5'. This "
                      "section is not part of the case identity: it may change between a run "
                      "and its restart.");
}

CheckpointSettings parse_checkpoint_parameters(ParameterSet& prm) {
  Subsection s(prm, "Checkpoint");
  CheckpointSettings c;
  c.interval = static_cast<std::uint64_t>(prm.get_integer("interval"));
  return c;
}

namespace {
nlohmann::json identity_parameters(const nlohmann::json& parameters) {
  nlohmann::json p = parameters;
  if (p.is_object())
    p.erase("Checkpoint");
  return p;
}
} // namespace

std::uint64_t parameter_hash(const nlohmann::json& parameters) {
  const std::string text = identity_parameters(parameters).dump();
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void put_case_identity(StateArchive& a, const nlohmann::json& parameters,
                       const std::filesystem::path& case_file) {
  ArchiveScope s(a, "case");
  a.put_scalar("parameter_hash", parameter_hash(parameters));
  a.put_string("parameters", identity_parameters(parameters).dump());
  a.put_string("case_file", case_file.string());
}

std::unique_ptr<Hdf5Archive> open_checkpoint(const std::filesystem::path& path,
                                             const nlohmann::json& parameters) {
  auto a = Hdf5Archive::open(path);
  if (!a->contains("case/parameter_hash"))
    throw Error(path.string() + ": not a checkpoint of a triaxial run (no case/parameter_hash)");
  const std::uint64_t saved = a->get_scalar<std::uint64_t>("case/parameter_hash");
  if (saved != parameter_hash(parameters)) {
    std::string first;
    try {
      const auto diff = nlohmann::json::diff(
          nlohmann::json::parse(a->get_string("case/parameters")), identity_parameters(parameters));
      if (!diff.empty())
        first = diff[0].value("path", "");
    } catch (const std::exception&) {
    }
    throw Error(path.string() + ": written for another case (" + a->get_string("case/case_file") +
                ") or other parameters" +
                (first.empty() ? std::string() : ": parameter " + first + " differs") +
                "; restart with the case file and --set options the checkpoint was written with");
  }
  return a;
}

void StageLoop::save(StateArchive& a) const {
  ArchiveScope s(a, "loop");
  a.put_scalar("stage", stage);
  a.put_scalar("started", started);
  a.put_scalar("stage_steps", stage_steps);
  a.put_scalar("steps", steps);
  a.put_scalar("confining_stress", confining_stress, "Pa");
  a.put_scalar("next_vtk_strain", next_vtk_strain, "1");
  a.put_scalar("sigma_bonded", sigma_bonded, "Pa");
  a.put_scalar("next_probe", next_probe);
}

void StageLoop::load(const StateArchive& a) {
  ArchiveScope s(a, "loop");
  stage = a.get_scalar<std::size_t>("stage");
  started = a.get_scalar<bool>("started");
  stage_steps = a.get_scalar<std::size_t>("stage_steps");
  steps = a.get_scalar<std::size_t>("steps");
  confining_stress = a.get_scalar<double>("confining_stress");
  next_vtk_strain = a.get_scalar<double>("next_vtk_strain");
  sigma_bonded = a.get_scalar<double>("sigma_bonded");
  next_probe = a.get_scalar<std::size_t>("next_probe");
}

void check_stable(const Simulation& sim, const TriaxialCell& cell) {
  const Particles& p = sim.particles;
  const double z0 = cell.bottom().point().z;
  const double z1 = cell.top().point().z;
  const double r_cell = cell.lateral().max_radius();
  auto cause = [&] {
    std::ostringstream c;
    c << "; likely cause: a time step too large for the contact or bond stiffness (dt = "
      << sim.time_step()
      << " s; lower 'Integration/time step' or its safety factor, or the "
         "bond stiffness), or servo gains too high";
    return c.str();
  };
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.x[k];
    const Vec3& v = p.v[k];
    const bool finite = std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) &&
                        std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
                        std::isfinite(p.w[k].x) && std::isfinite(p.w[k].y) &&
                        std::isfinite(p.w[k].z);
    std::string where;
    std::ostringstream w;
    w.precision(6);
    if (!finite) {
      w << "has a non-finite position or velocity (x = (" << x.x << ", " << x.y << ", " << x.z
        << ") m, v = (" << v.x << ", " << v.y << ", " << v.z << ") m/s)";
    } else if (x.z < z0 || x.z > z1) {
      w << "has left the cell through the " << (x.z < z0 ? "bottom" : "top")
        << " platen (z = " << x.z << " m, platens at " << z0 << " and " << z1 << " m)";
    } else if (const double rho = std::hypot(x.x, x.y); rho > r_cell + 2.0 * p.radius[k]) {
      w << "has left the cell through the lateral boundary (r = " << rho
        << " m, largest boundary radius " << r_cell << " m)";
    } else {
      continue;
    }
    std::ostringstream m;
    m << "unstable at step " << sim.steps_done() << " (t = " << sim.time() << " s): particle "
      << p.id[k] << " " << w.str() << cause();
    throw Error(m.str());
  }
}

} // namespace cemdem
