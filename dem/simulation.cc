#include "dem/simulation.h"
#include "dem/parallel.h"

#include "base/error.h"
#include "dem/boundary_law.h"
#include "dem/laws/registry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace cemdem {

namespace {
constexpr std::size_t kChunk = 4096;

// Sum of f(k) over [0, n) in fixed-size chunks: the same bits for any thread count.
template <typename F>
double chunked_sum(std::size_t n, F&& f) {
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  std::vector<double> part(nchunks, 0.0);
#pragma omp parallel for schedule(static) if (nchunks >= parallel_min_chunks)
  for (std::size_t c = 0; c < nchunks; ++c) {
    double s = 0;
    const std::size_t end = std::min(n, (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < end; ++k)
      s += f(k);
    part[c] = s;
  }
  double s = 0;
  for (double v : part)
    s += v;
  return s;
}
} // namespace

double rayleigh_time_step(double radius, double density, const Material& m) {
  return std::numbers::pi * radius * std::sqrt(density / m.shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

Simulation::Simulation() : law_(make_pair_law(false, nullptr)) {}

void Simulation::set_pair_interaction(std::unique_ptr<PairInteraction> law) {
  for (auto& b : boundaries_)
    give_contact_law(*law, *b);
  law_ = std::move(law);
}

Boundary& Simulation::add_boundary(std::unique_ptr<Boundary> b) {
  give_contact_law(*law_, *b);
  boundaries_.push_back(std::move(b));
  return *boundaries_.back();
}

void Simulation::give_contact_law(const PairInteraction& law, Boundary& b) {
  auto form = law.boundary_law();
  if (!form)
    throw Error("the pair law '" + law.name() + "' (Contact/law) has no boundary form, so it " +
                "cannot act on the boundary '" + b.name() + "'");
  b.set_contact_law(std::move(form));
}

double Simulation::rayleigh_time_step() const {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const Material& m = materials[particles.material[k]];
    const double r = particles.radius[k];
    const double rho = particles.mass[k] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    dt = std::min(dt, cemdem::rayleigh_time_step(r, rho, m));
  }
  return dt;
}

double Simulation::stable_time_step() const {
  return stable_time_step(rayleigh_time_step(), law_->max_stiffness_per_mass(particles, pairs_));
}

double Simulation::stable_time_step(double rayleigh_step, double stiffness_per_mass) {
  double dt = rayleigh_step;
  if (stiffness_per_mass > 0)
    dt = std::min(dt, 2.0 / std::sqrt(stiffness_per_mass));
  return dt;
}

void Simulation::set_time_step(double dt) {
  if (!(dt > 0))
    throw Error("time step must be positive, got " + std::to_string(dt) + " s");
  const double limit = stable_time_step();
  if (dt > limit) {
    std::ostringstream s;
    s << "time step " << dt << " s is above the stable limit " << limit
      << " s (Rayleigh step of the smallest particle"
      << (density_scaling_ != 1 ? ", with density scaling" : "") << "); use at most " << limit
      << " s, typically 0.1-0.3 of it";
    throw Error(s.str());
  }
  dt_ = dt;
}

void Simulation::set_density_scaling(double factor) {
  if (!(factor > 0))
    throw Error("density scaling factor must be positive");
  const double ratio = factor / density_scaling_;
  const auto kinetic = [&] {
    const EnergyBalance e = energy();
    return e.kinetic_translational + e.kinetic_rotational;
  };
  const double before = initialised_ ? kinetic() : 0.0;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    particles.mass[k] *= ratio;
    particles.inertia[k] *= ratio;
  }
  density_scaling_ = factor;
  if (initialised_)
    energy_initial_ += kinetic() - before;
}

void Simulation::initialise() {
  if (dt_ <= 0)
    set_time_step(0.2 * stable_time_step());
  if (exchange_)
    exchange_->rebuild(*this);
  else
    search_.build(particles, domain, pairs_);
  // The forces of the initial state: no time passes, so no shear increment
  // and no dissipation (the first step adds the first increment).
  const double dt = dt_;
  dt_ = 0;
  compute_forces();
  dt_ = dt;
  take_initial_state();
}

void Simulation::take_initial_state() {
  const EnergyBalance e = energy();
  energy_initial_ =
      e.kinetic_translational + e.kinetic_rotational + e.strain_pairs + e.strain_boundaries;
  initialised_ = true;
}

void Simulation::compute_forces() {
  if (exchange_) {
    exchange_->pair_forces(*this, out_, dissipated_, dt_);
  } else {
    out_.resize(pairs_.size());
    // Sets f and t to the pair sums (no zeroing pass before).
    law_->compute_and_assign(particles, domain, materials, pairs_, dt_, out_, dissipated_);
  }
  const ParticleDrift drift = search_.drift();
  for (auto& b : boundaries_) {
    b->set_drift(drift);
    b->add_forces(particles, materials, dt_, dissipated_);
  }
  if (exchange_)
    exchange_->boundary_sums(*this);
  if (norm2(gravity) > 0) {
    const std::size_t n = particles.size();
#pragma omp parallel for schedule(static) if (n >= parallel_min_items)
    for (std::size_t k = 0; k < n; ++k)
      particles.f[k] += (particles.mass[k] / density_scaling_) * gravity; // true weight
  }
}

void Simulation::step() {
  if (!initialised_)
    initialise();
  Particles& p = particles;
  const std::size_t n = p.size();
  const double dt = dt_, h = 0.5 * dt_;

  // Half kick and drift in one pass.
#pragma omp parallel for schedule(static) if (n >= parallel_min_items)
  for (std::size_t k = 0; k < n; ++k) {
    if (!p.fixed[k]) {
      p.v[k] += (h / p.mass[k]) * p.f[k];
      p.w[k] += (h / p.inertia[k]) * p.t[k];
    }
    p.x[k] += dt * p.v[k];
  }
  // The drift leaves v as the half kick made it.
  if (exchange_)
    exchange_->after_drift(*this);
  if (norm2(gravity) > 0)
    work_gravity_ +=
        dt * chunked_sum(n, [&](std::size_t k) {
          return p.is_ghost(k) ? 0.0 : p.mass[k] / density_scaling_ * dot(gravity, p.v[k]);
        });

  for (auto& b : boundaries_)
    b->advance(time_, dt);
  time_ += dt;
  ++step_;

  bool due = search_.needs_rebuild(p);
  if (exchange_)
    due = exchange_->rebuild_due(due);
  if (due) {
    if (exchange_) {
      exchange_->rebuild(*this); // migration: the particles change
    } else {
      check_finite();
      search_.build(p, domain, pairs_);
    }
  }
  compute_forces();

  const std::size_t m = p.size();
#pragma omp parallel for schedule(static) if (m >= parallel_min_items)
  for (std::size_t k = 0; k < m; ++k) {
    if (p.fixed[k])
      continue;
    p.v[k] += (h / p.mass[k]) * p.f[k];
    p.w[k] += (h / p.inertia[k]) * p.t[k];
  }
}

std::size_t Simulation::contacts() const {
  std::size_t c = 0;
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const Vec3 d = domain.minimum_image(particles.x[pairs_.j[q]] - particles.x[pairs_.i[q]]);
    const double rs = particles.radius[pairs_.i[q]] + particles.radius[pairs_.j[q]];
    c += norm2(d) < rs * rs;
  }
  return c;
}

void Simulation::rebase_energy() {
  energy_initial_ += energy().error();
}

void EnergySums::append_words(std::vector<std::int64_t>& w) const {
  for (const ExactSum* s :
       {&kinetic_translational, &kinetic_rotational, &strain_pairs, &strain_boundaries})
    cemdem::append_words(w, *s);
}

EnergySums EnergySums::read_words(const std::vector<std::int64_t>& w, std::size_t& at) {
  EnergySums e;
  for (ExactSum* s :
       {&e.kinetic_translational, &e.kinetic_rotational, &e.strain_pairs, &e.strain_boundaries})
    *s = cemdem::read_words(w, at);
  return e;
}

EnergySums Simulation::energy_sums() const {
  const Particles& p = particles;
  EnergySums e;
  // A ghost's energy is its owner's (dem/particles.h).
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k)) {
      e.kinetic_translational += 0.5 * p.mass[k] * norm2(p.v[k]);
      e.kinetic_rotational += 0.5 * p.inertia[k] * norm2(p.w[k]);
    }
  e.strain_pairs = law_->strain_energy(p, domain, materials, pairs_);
  for (const auto& b : boundaries_)
    e.strain_boundaries += b->strain_energy(p, materials);
  return e;
}

EnergyBalance energy_balance(const EnergySums& s, const StepTallies& t, double released_bonds,
                             double work_boundaries, double initial) {
  EnergyBalance e;
  e.kinetic_translational = s.kinetic_translational.value();
  e.kinetic_rotational = s.kinetic_rotational.value();
  e.strain_pairs = s.strain_pairs.value();
  e.strain_boundaries = s.strain_boundaries.value();
  e.work_boundaries = work_boundaries;
  e.dissipated_damping = t.dissipated.damping;
  e.dissipated_friction = t.dissipated.friction;
  e.released_bonds = released_bonds;
  e.work_gravity = t.work_gravity;
  e.initial = initial;
  return e;
}

double Simulation::work_boundaries() const {
  double work = 0;
  for (const auto& b : boundaries_)
    work += b->work();
  return work;
}

EnergyBalance Simulation::energy_of(const EnergySums& s) const {
  return energy_balance(s, tallies(), law_->energy_released(), work_boundaries(), energy_initial_);
}

EnergyBalance Simulation::energy() const {
  return energy_of(energy_sums());
}

void Simulation::check_finite() const {
  if (const auto i = first_non_finite())
    throw Error(i->message);
}

std::optional<Instability> Simulation::first_non_finite() const {
  const Particles& p = particles;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool ok = std::isfinite(p.x[k].x) && std::isfinite(p.x[k].y) && std::isfinite(p.x[k].z) &&
                    std::isfinite(p.v[k].x) && std::isfinite(p.v[k].y) && std::isfinite(p.v[k].z) &&
                    std::isfinite(p.w[k].x) && std::isfinite(p.w[k].y) && std::isfinite(p.w[k].z);
    if (!ok) {
      std::ostringstream s;
      s << "unstable at step " << step_ << " (t = " << time_ << " s): particle " << p.id[k]
        << " has a non-finite position or velocity (x = (" << p.x[k].x << ", " << p.x[k].y << ", "
        << p.x[k].z << ") m, v = (" << p.v[k].x << ", " << p.v[k].y << ", " << p.v[k].z
        << ") m/s); likely cause: a time step too large for the contact or bond stiffness (dt = "
        << dt_ << " s): reduce the time step";
      return Instability{p.id[k], s.str()};
    }
  }
  return std::nullopt;
}

void Simulation::save(StateArchive& a) const {
  ArchiveScope s(a, "simulation");
  {
    ArchiveScope sp(a, "particles");
    const Particles& p = particles;
    a.put("id", p.id);
    a.put("position", p.x, "m");
    a.put("velocity", p.v, "m/s");
    a.put("angular_velocity", p.w, "rad/s");
    a.put("force", p.f, "N");
    a.put("torque", p.t, "N m");
    a.put("radius", p.radius, "m");
    a.put("mass", p.mass, "kg");
    a.put("inertia", p.inertia, "kg m^2");
    a.put("material", p.material);
    a.put("fixed", p.fixed);
    // A rank's part of a distributed run (a restore point's, never a
    // checkpoint's: those hold the whole state).
    if (!p.ghost.empty())
      a.put("ghost", p.ghost);
  }
  a.put_scalar("time", time_, "s");
  a.put_scalar("steps_done", step_);
  a.put_scalar("time_step", dt_, "s");
  a.put_scalar("density_scaling", density_scaling_, "1");
  a.put_scalar("gravity", gravity, "m/s^2");
  a.put_scalar("domain_lo", domain.lo, "m");
  a.put_scalar("domain_hi", domain.hi, "m");
  a.put("domain_periodic",
        std::vector<std::uint8_t>{domain.periodic[0], domain.periodic[1], domain.periodic[2]});
  a.put_scalar("dissipated_damping", dissipated_.damping, "J");
  a.put_scalar("dissipated_friction", dissipated_.friction, "J");
  a.put_scalar("work_gravity", work_gravity_, "J");
  a.put_scalar("energy_initial", energy_initial_, "J");
  a.put_scalar("initialised", initialised_);
  a.put_string("pair_law_name", law_->name());
  search_.save(a);
  save_pair_list(a, pairs_);
  {
    ArchiveScope so(a, "pair_output");
    std::vector<Vec3> f(out_.size()), ti(out_.size()), tj(out_.size());
    for (std::size_t q = 0; q < out_.size(); ++q) {
      f[q] = out_[q].force;
      ti[q] = out_[q].torque_i;
      tj[q] = out_[q].torque_j;
    }
    a.put("force", f, "N");
    a.put("torque_i", ti, "N m");
    a.put("torque_j", tj, "N m");
  }
  {
    ArchiveScope sl(a, "pair_law");
    law_->save(a);
  }
  a.put_scalar("boundary_count", boundaries_.size());
  for (std::size_t k = 0; k < boundaries_.size(); ++k) {
    ArchiveScope sb(a, "boundaries/" + std::to_string(k));
    a.put_string("boundary_name", boundaries_[k]->name());
    boundaries_[k]->save(a);
  }
}

void Simulation::load(const StateArchive& a) {
  ArchiveScope s(a, "simulation");
  const std::string law = a.get_string("pair_law_name");
  if (law != law_->name())
    throw Error(a.description() + ": saved with the pair law '" + law + "', this case uses '" +
                law_->name() + "'");
  const std::size_t nb = a.get_scalar<std::size_t>("boundary_count");
  if (nb != boundaries_.size())
    throw Error(a.description() + ": saved with " + std::to_string(nb) +
                " boundaries, this case has " + std::to_string(boundaries_.size()));
  for (std::size_t k = 0; k < nb; ++k) {
    ArchiveScope sb(a, "boundaries/" + std::to_string(k));
    const std::string saved = a.get_string("boundary_name");
    const std::vector<std::string> former = boundaries_[k]->former_names();
    if (saved != boundaries_[k]->name() &&
        std::find(former.begin(), former.end(), saved) == former.end())
      throw Error(a.description() + ": boundary " + std::to_string(k) + " is '" + saved +
                  "', this case has '" + boundaries_[k]->name() + "'");
  }
  {
    ArchiveScope sp(a, "particles");
    Particles p;
    a.get("id", p.id);
    a.get("position", p.x);
    a.get("velocity", p.v);
    a.get("angular_velocity", p.w);
    a.get("force", p.f);
    a.get("torque", p.t);
    a.get("radius", p.radius);
    a.get("mass", p.mass);
    a.get("inertia", p.inertia);
    a.get("material", p.material);
    a.get("fixed", p.fixed);
    if (a.contains("ghost"))
      a.get("ghost", p.ghost);
    const std::size_t n = p.id.size();
    for (std::size_t len :
         {p.x.size(), p.v.size(), p.w.size(), p.f.size(), p.t.size(), p.radius.size(),
          p.mass.size(), p.inertia.size(), p.material.size(), p.fixed.size()})
      if (len != n)
        throw Error(a.description() + ": particle arrays of different lengths");
    if (!p.ghost.empty() && p.ghost.size() != n)
      throw Error(a.description() + ": particle arrays of different lengths");
    for (std::uint16_t m : p.material)
      if (m >= materials.size())
        throw Error(a.description() + ": a particle has material " + std::to_string(m) +
                    ", this case has " + std::to_string(materials.size()) + " materials");
    particles = std::move(p);
  }
  time_ = a.get_scalar<double>("time");
  step_ = a.get_scalar<std::size_t>("steps_done");
  dt_ = a.get_scalar<double>("time_step");
  density_scaling_ = a.get_scalar<double>("density_scaling");
  gravity = a.get_scalar<Vec3>("gravity");
  domain.lo = a.get_scalar<Vec3>("domain_lo");
  domain.hi = a.get_scalar<Vec3>("domain_hi");
  const auto periodic = a.get_array<std::uint8_t>("domain_periodic");
  if (periodic.size() != 3)
    throw Error(a.description() + ": domain_periodic must have 3 entries");
  for (int k = 0; k < 3; ++k)
    domain.periodic[k] = periodic[k] != 0;
  dissipated_.damping = a.get_scalar<double>("dissipated_damping");
  dissipated_.friction = a.get_scalar<double>("dissipated_friction");
  work_gravity_ = a.get_scalar<double>("work_gravity");
  energy_initial_ = a.get_scalar<double>("energy_initial");
  initialised_ = a.get_scalar<bool>("initialised");
  search_.load(a);
  load_pair_list(a, pairs_);
  {
    ArchiveScope so(a, "pair_output");
    const auto f = a.get_array<Vec3>("force");
    const auto ti = a.get_array<Vec3>("torque_i");
    const auto tj = a.get_array<Vec3>("torque_j");
    if (ti.size() != f.size() || tj.size() != f.size())
      throw Error(a.description() + ": pair output arrays of different lengths");
    out_.resize(f.size());
    for (std::size_t q = 0; q < f.size(); ++q)
      out_[q] = PairOutput{f[q], ti[q], tj[q]};
  }
  {
    ArchiveScope sl(a, "pair_law");
    law_->load(a);
  }
  for (std::size_t k = 0; k < nb; ++k) {
    ArchiveScope sb(a, "boundaries/" + std::to_string(k));
    boundaries_[k]->load(a);
  }
}

} // namespace cemdem

#include "base/parameters.h"

namespace cemdem {

void declare_simulation_parameters(ParameterSet& prm) {
  {
    Subsection s(prm, "Integration");
    prm.declare_double("time step", 0.0, 0.0, 1e300,
                       "Time step [s]; 0 chooses 'time step safety factor' x the stable step. "
                       "A step above the stable limit (the Rayleigh step of the smallest "
                       "particle) is refused.");
    prm.declare_double("time step safety factor", 0.2, 1e-6, 1.0,
                       "Fraction of the stable step used when 'time step' is 0 [-].");
    prm.declare_double("density scaling", 1.0, 1e-6, 1e12,
                       "Factor on every particle's mass and inertia [-]; > 1 allows larger steps "
                       "in quasi-static runs, and is reported in the summary. Keep 1 for any "
                       "dynamic measurement.");
    prm.declare_doubles("gravity", "0, 0, 0", -1e300, 1e300,
                        "Gravitational acceleration (x, y, z) [m/s^2].");
  }
  prm.declare_former_name("Neighbour search", "Neighbor search");
  {
    Subsection s(prm, "Neighbor search");
    prm.declare_double("skin", 0.0, 0.0, 1e300,
                       "Verlet skin [m]: pairs whose surfaces are closer than this are listed; "
                       "the list is rebuilt when a particle has moved half of it. "
                       "0 chooses 0.2 x the smallest radius.");
    prm.declare_integer("sort interval", 20, 0, 1000000,
                        "Re-sort the particles along the cell grid every this many list "
                        "rebuilds, for memory locality (0: never) [-].");
    prm.declare_double("rebalance threshold", 1.2, 1.0, 1e300,
                       "Under mpirun: at a list rebuild where the largest number of particles "
                       "a rank owns exceeds this multiple of the mean, the space is cut anew "
                       "with as many particles in each rank's box (the trajectory stays the "
                       "same bits); a large value (1e300) never re-cuts [-].");
    prm.declare_selection("decomposition", "bisection", "bisection|slabs",
                          "Under mpirun: how the space is cut into one box per rank. "
                          "'bisection': recursive coordinate bisection, each cut across the "
                          "axis its particles spread farthest along (boxes near cubes: the "
                          "fewest ghosts beyond 2 ranks); 'slabs': every cut across one axis "
                          "(at most two neighbours per rank). Either gives the same trajectory "
                          "bits; only the traffic differs.");
  }
  {
    Subsection s(prm, "Domain");
    prm.declare_bool("periodic x", false, "Periodic in x between the box faces.");
    prm.declare_bool("periodic y", false, "Periodic in y between the box faces.");
    prm.declare_bool("periodic z", false, "Periodic in z between the box faces.");
    prm.declare_doubles("box lower corner", "0, 0, 0", -1e300, 1e300,
                        "Lower corner of the box (x, y, z) [m]; used in periodic directions.");
    prm.declare_doubles("box upper corner", "1, 1, 1", -1e300, 1e300,
                        "Upper corner of the box (x, y, z) [m]; used in periodic directions.");
  }
}

SimulationSettings parse_simulation_parameters(ParameterSet& prm) {
  SimulationSettings st;
  {
    Subsection s(prm, "Domain");
    st.domain.periodic = {prm.get_bool("periodic x"), prm.get_bool("periodic y"),
                          prm.get_bool("periodic z")};
    st.domain.lo = to_vec3(prm.get_triple("box lower corner"));
    st.domain.hi = to_vec3(prm.get_triple("box upper corner"));
    for (int k = 0; k < 3; ++k)
      if (st.domain.periodic[k] && !(st.domain.hi[k] > st.domain.lo[k]))
        prm.fail("box upper corner", std::string("must exceed the lower corner in the periodic "
                                                 "direction ") +
                                         "xyz"[k]);
  }
  {
    Subsection s(prm, "Neighbor search");
    st.skin = prm.get_double("skin");
    st.sort_interval = static_cast<int>(prm.get_integer("sort interval"));
    st.rebalance_threshold = prm.get_double("rebalance threshold");
    st.decomposition = prm.get("decomposition");
  }
  {
    Subsection s(prm, "Integration");
    st.gravity = to_vec3(prm.get_triple("gravity"));
    st.density_scaling = prm.get_double("density scaling");
    st.time_step = prm.get_double("time step");
    st.safety = prm.get_double("time step safety factor");
  }
  return st;
}

void apply_time_step(const SimulationSettings& st, Simulation& sim, ParameterSet& prm) {
  Subsection s(prm, "Integration");
  try {
    sim.set_time_step(st.time_step > 0 ? st.time_step : st.safety * sim.stable_time_step());
  } catch (const Error& e) {
    prm.fail("time step", e.what());
  }
}

void apply_simulation_settings(const SimulationSettings& st, Simulation& sim, ParameterSet& prm,
                               bool with_time_step) {
  sim.domain = st.domain;
  for (std::size_t k = 0; k < sim.particles.size(); ++k)
    for (int d = 0; d < 3; ++d)
      if (sim.domain.periodic[d] &&
          (sim.particles.x[k][d] < sim.domain.lo[d] || sim.particles.x[k][d] > sim.domain.hi[d])) {
        Subsection s(prm, "Domain");
        prm.fail("box lower corner", "particle " + std::to_string(sim.particles.id[k]) +
                                         " lies outside the periodic box");
      }
  double skin = st.skin;
  if (skin == 0) {
    double rmin = 1e300;
    for (double r : sim.particles.radius)
      rmin = std::min(rmin, r);
    skin = 0.2 * rmin;
  }
  sim.neighbor_search().set_skin(skin);
  sim.neighbor_search().set_sort_interval(st.sort_interval);
  sim.gravity = st.gravity;
  sim.set_density_scaling(st.density_scaling);
  if (with_time_step)
    apply_time_step(st, sim, prm);
}

} // namespace cemdem
