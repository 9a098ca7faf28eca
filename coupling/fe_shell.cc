#include "coupling/fe_shell.h"

#include "dem/error.h"
#include "dem/hertz_mindlin.h"
#include "dem/parameters.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

namespace cemdem {

void declare_fe_shell_parameters(ParameterSet& prm) {
  Subsection s(prm, "FE shell");
  prm.declare_double("element size over D50", 1.0, 0.05, 100.0,
                     "Edge length of the shell's cells over D50 [-]; the mesh of the sleeve is "
                     "built on the specimen (radius, height) with cells of about this size. "
                     "The sleeve's material is the 'Membrane' subsection.");
  prm.declare_double("pressure ramp time", 0.05, 0.0, 1e6,
                     "Time over which the cell pressure moves to a new value [s] (0: at once). "
                     "A sudden pressure throws the light sleeve onto the grains.");
  prm.declare_double("node stability", 0.5, 1e-3, 1.0,
                     "Largest allowed fraction of the critical step of a shell node on its "
                     "particle contacts, 2 sqrt(m / sum k w^2) [-]; beyond it the run stops.");
}

FeShellSettings parse_fe_shell_parameters(ParameterSet& prm) {
  Subsection s(prm, "FE shell");
  FeShellSettings f;
  f.element_size = prm.get_double("element size over D50");
  f.pressure_ramp_time = prm.get_double("pressure ramp time");
  f.node_stability = prm.get_double("node stability");
  return f;
}

namespace {

Vec3 vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}

struct Timer {
  double& total;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~Timer() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

} // namespace

FeShell::FeShell(const membrane::MembraneParameters& parameters, std::uint16_t material,
                 const FeShellSettings& settings)
    : material_(material), settings_(settings), h0_(parameters.height) {
  try {
    membrane_ = std::make_unique<membrane::Membrane>(parameters);
  } catch (const std::exception& e) {
    throw Error(std::string("FE shell: ") + e.what());
  }
  membrane::Membrane& m = *membrane_;
  std::vector<std::array<unsigned int, 4>> cells(m.n_cells());
  for (unsigned int c = 0; c < m.n_cells(); ++c)
    cells[c] = m.cell_nodes(c);
  facets_ = split_cells(cells);
  end_node_.assign(m.n_nodes(), false);
  for (auto ring : {membrane::EndRing::bottom, membrane::EndRing::top})
    for (unsigned int n : m.ring_nodes(ring))
      end_node_[n] = true;
  node_force_.assign(m.n_nodes(), {0, 0, 0});
  node_stiffness_.assign(m.n_nodes(), 0.0);
  z_top_ = h0_;
  // Within a step the platens move at the speed they had over the last one:
  // exact for the constant-speed press, one step behind a servo's change.
  m.prescribe_end_ring(membrane::EndRing::bottom, [this](double t) {
    return membrane::Vec3{0, 0, z_bottom_ + vz_bottom_ * (t - t_platens_)};
  });
  m.prescribe_end_ring(membrane::EndRing::top, [this](double t) {
    return membrane::Vec3{0, 0, z_top_ + vz_top_ * (t - t_platens_) - h0_};
  });
  // Positive membrane pressure inflates; the cell pressure presses inwards.
  m.set_pressure([this](double t) { return -pressure_at(t); }, false);
  volume_ = m.enclosed_volume();
}

FeShell::~FeShell() = default;

double FeShell::pressure_at(double t) const {
  if (!(settings_.pressure_ramp_time > 0))
    return target_;
  const double s = std::clamp((t - ramp_start_) / settings_.pressure_ramp_time, 0.0, 1.0);
  return ramp_from_ + s * (target_ - ramp_from_);
}

double FeShell::applied_pressure() const {
  return pressure_at(time_);
}

void FeShell::set_confining_stress(double sigma) {
  if (sigma == target_)
    return;
  ramp_from_ = pressure_at(time_);
  ramp_start_ = time_;
  target_ = sigma;
}

void FeShell::follow_platens(double z_bottom, double z_top) {
  if (time_ > t_platens_) {
    vz_bottom_ = (z_bottom - z_bottom_) / (time_ - t_platens_);
    vz_top_ = (z_top - z_top_) / (time_ - t_platens_);
  }
  z_bottom_ = z_bottom;
  z_top_ = z_top;
  t_platens_ = time_;
}

void FeShell::advance(double time, double dt) {
  Timer timer{wall_time_};
  membrane::Membrane& m = *membrane_;
  time_ = time + dt;
  if (frozen_) {
    m.set_time(time_);
    vz_bottom_ = vz_top_ = 0;
    return;
  }
  m.set_time(time);
  try {
    const int n = static_cast<int>(std::ceil(dt / m.stable_time_step() - 1e-12));
    const double h = dt / n;
    Timer shell_timer{wall_time_shell_};
    substeps_ += static_cast<std::size_t>(n);
    for (int s = 0; s < n; ++s) {
      for (unsigned int k = 0; k < m.n_nodes(); ++k)
        if (!end_node_[k])
          m.add_nodal_force(k, node_force_[k]);
      const double p_mid = -pressure_at(time + (s + 0.5) * h);
      m.step(h);
      const double v = m.enclosed_volume();
      pressure_work_ += p_mid * (v - volume_);
      volume_ = v;
    }
  } catch (const std::exception& e) {
    throw Error(std::string("FE shell at t = ") + std::to_string(time) + " s: " + e.what());
  }
}

void FeShell::add_forces(Particles& p, const MaterialTable& materials, double dt,
                         EnergyTally& dissipated) {
  Timer timer{wall_time_};
  const auto& x = membrane_->positions();
  const auto& v = membrane_->velocities();
  if (!(skin_ > 0)) {
    // A quarter of the largest radius: a rebuild every few hundred steps of
    // quasi-static motion, a handful of candidate facets per grain.
    for (double r : p.radius)
      skin_ = std::max(skin_, 0.25 * r);
  }
  neighbours_.update(facets_, x, p, skin_);
  std::fill(node_force_.begin(), node_force_.end(), std::array<double, 3>{0, 0, 0});
  std::fill(node_stiffness_.begin(), node_stiffness_.end(), 0.0);
  contacts_.begin_step();
  Vec3 total;
  double power = 0, radial = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto [first, last] = neighbours_.of(k);
    if (first == last)
      continue;
    const double r = p.radius[k];
    ClosestPoint best{{}, {}, std::numeric_limits<double>::max()};
    std::uint32_t facet = 0;
    const double r2 = r * r;
    for (const std::uint32_t* f = first; f != last; ++f) {
      const auto& nd = facets_[*f].node;
      const ClosestPoint c =
          closest_point_on_triangle(p.x[k], vec(x[nd[0]]), vec(x[nd[1]]), vec(x[nd[2]]));
      if (c.distance2 < best.distance2) {
        best = c;
        facet = *f;
      }
    }
    if (!(best.distance2 < r2))
      continue;
    const auto& nd = facets_[facet].node;
    const Vec3 a = vec(x[nd[0]]), b = vec(x[nd[1]]), c = vec(x[nd[2]]);
    const Vec3 inward_raw = cross(c - a, b - a);
    const double area2 = norm(inward_raw);
    if (!(area2 > 0))
      continue; // a collapsed facet; its neighbours carry the contact
    const Vec3 inward = inward_raw / area2;
    const Vec3 d = p.x[k] - best.point;
    const double dist = std::sqrt(best.distance2);
    Vec3 n;
    double overlap;
    if (dot(d, inward) >= 0) {
      n = dist > 0 ? d / dist : inward;
      overlap = r - dist;
    } else {
      n = inward;
      overlap = r + dist;
    }
    Vec3 vs;
    for (int i = 0; i < 3; ++i)
      vs += best.w[i] * vec(v[nd[i]]);
    const PairMaterial& pm = materials.pair(material_, p.material[k]);
    const Vec3 f = contacts_.apply_at(p, k, n, overlap, best.point, vs, pm, dt, dissipated);
    const double kn = hertz::normal_stiffness_tangent(pm, r, overlap);
    for (int i = 0; i < 3; ++i) {
      auto& nf = node_force_[nd[i]];
      nf[0] -= best.w[i] * f.x;
      nf[1] -= best.w[i] * f.y;
      nf[2] -= best.w[i] * f.z;
      node_stiffness_[nd[i]] += kn * best.w[i] * best.w[i];
    }
    total -= f;
    power += dot(f, vs);
    const double rho = std::hypot(best.point.x, best.point.y);
    if (rho > 0)
      radial -= (f.x * best.point.x + f.y * best.point.y) / rho;
  }
  contacts_.end_step();
  force_ = total;
  radial_force_ = radial;
  work_ += power * dt;
  if (frozen_)
    return;
  const auto& mass = membrane_->nodal_masses();
  const double limit = 2.0 * settings_.node_stability;
  for (std::size_t k = 0; k < mass.size(); ++k) {
    if (end_node_[k] || !(node_stiffness_[k] * dt * dt > limit * limit * mass[k]))
      continue;
    const double critical = 2.0 * std::sqrt(mass[k] / node_stiffness_[k]);
    std::ostringstream s;
    s << "FE shell: node " << k << " is too light for its particle contacts: the time step " << dt
      << " s exceeds " << settings_.node_stability << " of its critical step " << critical
      << " s (mass " << mass[k] << " kg, contact stiffness " << node_stiffness_[k]
      << " N/m); raise 'Membrane/density' by at least "
      << std::pow(dt / (settings_.node_stability * critical), 2)
      << " times (the sleeve's inertia is immaterial in a quasi-static test) or shorten "
         "'Integration/time step'";
    throw Error(s.str());
  }
}

double FeShell::strain_energy(const Particles&, const MaterialTable& materials) const {
  return contacts_.strain_energy(materials, material_);
}

void FeShell::add_contact_stress(Tensor3& sum) const {
  contacts_.add_contact_stress(sum);
}

double FeShell::lateral_area() const {
  return 2.0 * std::numbers::pi * mean_radius() * height();
}

double FeShell::radial_stress() const {
  return radial_force_ / lateral_area();
}

double FeShell::membrane_stress() const {
  const std::vector<membrane::Vec3> f = membrane_->internal_forces();
  const auto& x = membrane_->positions();
  double outward = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (end_node_[k])
      continue;
    const double rho = std::hypot(x[k][0], x[k][1]);
    if (rho > 0)
      outward += (f[k][0] * x[k][0] + f[k][1] * x[k][1]) / rho;
  }
  return outward / lateral_area();
}

double FeShell::stress_error() const {
  const double t = std::max(target_, 1e-300);
  return std::abs(radial_stress() - target_ - membrane_stress()) / t;
}

double FeShell::enclosed_volume() const {
  return membrane_->enclosed_volume();
}

double FeShell::mean_radius() const {
  return std::sqrt(enclosed_volume() / (std::numbers::pi * height()));
}

std::vector<std::array<double, 2>> FeShell::radius_profile() const {
  const membrane::Membrane& m = *membrane_;
  const auto& x = m.positions();
  std::vector<std::array<double, 2>> out;
  for (unsigned int j = 0; j <= m.cells_along(); ++j) {
    // The radius of the circle with the area of the node ring's polygon.
    double area = 0, z = 0;
    for (unsigned int i = 0; i < m.cells_around(); ++i) {
      const auto& a = x[m.node(i, j)];
      const auto& b = x[m.node((i + 1) % m.cells_around(), j)];
      area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
      z += a[2];
    }
    out.push_back({z / m.cells_around(), std::sqrt(std::abs(area) / std::numbers::pi)});
  }
  return out;
}

ShellEnergy FeShell::shell_energy() const {
  const membrane::Energies e = membrane_->energies();
  return {e.kinetic, e.membrane + e.bending, pressure_work_};
}

nlohmann::json FeShell::report() const {
  const membrane::Membrane& m = *membrane_;
  const ShellEnergy e = shell_energy();
  return {{"type", "fe shell"},
          {"cells_around", m.cells_around()},
          {"cells_along", m.cells_along()},
          {"nodes", m.n_nodes()},
          {"cell_pressure", applied_pressure()},
          {"membrane_stress", membrane_stress()},
          {"shell_steps", substeps_},
          {"contact_list_builds", neighbours_.builds()},
          {"stable_time_step", m.stable_time_step()},
          {"energy",
           {{"kinetic", e.kinetic}, {"strain", e.strain}, {"pressure_work", e.pressure_work}}},
          {"wall_time_s", wall_time_},
          {"wall_time_shell_steps_s", wall_time_shell_}};
}

void FeShell::write_paraview(const std::filesystem::path& dir, double) {
  // Normal contact force per cell over the cell's current area: what the
  // grains press into the sleeve.
  membrane::Membrane& m = *membrane_;
  const auto& x = m.positions();
  std::vector<double> pressure(m.n_cells(), 0.0);
  const auto& nf = node_force_;
  for (unsigned int c = 0; c < m.n_cells(); ++c) {
    const auto nd = m.cell_nodes(c);
    const Vec3 d1 = vec(x[nd[3]]) - vec(x[nd[0]]), d2 = vec(x[nd[2]]) - vec(x[nd[1]]);
    const double area = 0.5 * norm(cross(d1, d2));
    Vec3 normal = cross(d1, d2);
    normal = normal / std::max(norm(normal), 1e-300);
    double f = 0;
    // Each node's force shared among the four cells around it.
    for (unsigned int q = 0; q < 4; ++q)
      f += 0.25 * dot(vec(nf[nd[q]]), normal);
    pressure[c] = area > 0 ? f / area : 0.0;
  }
  m.set_contact_pressure(pressure);
  m.write_output(dir.string(), "membrane");
}

} // namespace cemdem
