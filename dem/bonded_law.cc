#include "dem/bonded_law.h"
#include "dem/parallel.h"

#include "base/error.h"
#include "dem/atomic_file.h"
#include "dem/bonded_law_kernel.inc"
#include "dem/vtk_output.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

namespace cemdem {

namespace {

// `b` checked and made intact and stress-free, as the store takes a new bond.
Bond fresh_bond(Bond b) {
  auto check = [&](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(std::string("parallel bond between particles ") + std::to_string(b.gid_a) +
                  " and " + std::to_string(b.gid_b) + ": " + what + " must be positive, got " +
                  std::to_string(v));
  };
  check(b.radius, "bond radius");
  check(b.kn, "normal stiffness per unit area");
  check(b.ks, "shear stiffness per unit area");
  check(b.sigma_c, "normal (tensile) strength");
  check(b.tau_c, "shear strength");
  if (!(b.moment_factor >= 0 && b.moment_factor <= 1))
    throw Error(std::string("parallel bond between particles ") + std::to_string(b.gid_a) +
                " and " + std::to_string(b.gid_b) +
                ": moment contribution factor must lie in [0, 1], got " +
                std::to_string(b.moment_factor));
  if (b.gid_a == b.gid_b)
    throw Error("parallel bond of particle " + std::to_string(b.gid_a) + " with itself");
  b.set_radius(b.radius);
  b.fn = 0;
  b.fs = {};
  b.mt = 0;
  b.mb = {};
  b.state = BondState::intact;
  return b;
}

} // namespace

std::int32_t BondedHertzMindlinLaw::add_bond(Bond b) {
  return add_bond(b, static_cast<std::uint32_t>(bonds_.size()));
}

std::int32_t BondedHertzMindlinLaw::add_bond(Bond b, std::uint32_t serial) {
  b = fresh_bond(b);
  if (bonds_.size() >= static_cast<std::size_t>(INT32_MAX))
    throw Error("too many bonds for PairState.bond");
  b.serial = serial;
  bonds_.push_back(b);
  return static_cast<std::int32_t>(bonds_.size() - 1);
}

std::int32_t BondedHertzMindlinLaw::find_bond(GlobalId a, GlobalId b) const {
  for (std::size_t k = 0; k < bonds_.size(); ++k)
    if ((bonds_[k].gid_a == a && bonds_[k].gid_b == b) ||
        (bonds_[k].gid_a == b && bonds_[k].gid_b == a))
      return static_cast<std::int32_t>(k);
  return -1;
}

std::vector<BondFailureEvent> BondedHertzMindlinLaw::take_events() {
  std::vector<BondFailureEvent> e;
  e.swap(events_);
  return e;
}

void BondedHertzMindlinLaw::save(StateArchive& a) const {
  {
    ArchiveScope s(a, "bonds");
    const std::size_t n = bonds_.size();
    std::vector<GlobalId> ga(n), gb(n);
    std::vector<double> radius(n), area(n), inertia(n), polar(n), kn(n), ks(n), sc(n), tc(n), fn(n),
        mt(n), mf(n);
    std::vector<Vec3> fs(n), mb(n), nn(n);
    std::vector<std::uint8_t> state(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Bond& b = bonds_[k];
      ga[k] = b.gid_a;
      gb[k] = b.gid_b;
      radius[k] = b.radius;
      area[k] = b.area;
      inertia[k] = b.inertia;
      polar[k] = b.polar;
      kn[k] = b.kn;
      ks[k] = b.ks;
      sc[k] = b.sigma_c;
      tc[k] = b.tau_c;
      mf[k] = b.moment_factor;
      fn[k] = b.fn;
      fs[k] = b.fs;
      mt[k] = b.mt;
      mb[k] = b.mb;
      nn[k] = b.n;
      state[k] = static_cast<std::uint8_t>(b.state);
    }
    a.put("gid_a", ga);
    a.put("gid_b", gb);
    a.put("radius", radius, "m");
    a.put("area", area, "m^2");
    a.put("inertia", inertia, "m^4");
    a.put("polar", polar, "m^4");
    a.put("kn", kn, "Pa/m");
    a.put("ks", ks, "Pa/m");
    a.put("sigma_c", sc, "Pa");
    a.put("tau_c", tc, "Pa");
    a.put("moment_factor", mf, "1");
    a.put("fn", fn, "N");
    a.put("fs", fs, "N");
    a.put("mt", mt, "N m");
    a.put("mb", mb, "N m");
    a.put("n", nn, "1");
    a.put("state", state);
    // A rank's store (distributed/exchange.h) holds a part of the serial
    // store: its bonds keep their serial indices. A whole store's are its own.
    std::vector<std::uint32_t> serial(n);
    bool whole = true;
    for (std::size_t k = 0; k < n; ++k) {
      serial[k] = bonds_[k].serial;
      whole = whole && serial[k] == k;
    }
    if (!whole)
      a.put("serial", serial);
  }
  {
    ArchiveScope s(a, "pending_events");
    const std::size_t n = events_.size();
    std::vector<std::uint64_t> step(n), ga(n), gb(n);
    std::vector<double> time(n), sigma(n), tau(n), loading(n), energy(n);
    std::vector<Vec3> pos(n);
    std::vector<std::uint8_t> mode(n);
    std::vector<std::uint32_t> bond(n);
    for (std::size_t k = 0; k < n; ++k) {
      const BondFailureEvent& e = events_[k];
      step[k] = e.step;
      time[k] = e.time;
      pos[k] = e.position;
      mode[k] = static_cast<std::uint8_t>(e.mode);
      sigma[k] = e.sigma;
      tau[k] = e.tau;
      loading[k] = e.loading;
      energy[k] = e.energy;
      bond[k] = e.bond;
      ga[k] = e.gid_a;
      gb[k] = e.gid_b;
    }
    a.put("step", step);
    a.put("time", time, "s");
    a.put("position", pos, "m");
    a.put("mode", mode);
    a.put("sigma", sigma, "Pa");
    a.put("tau", tau, "Pa");
    a.put("loading", loading, "1");
    a.put("energy", energy, "J");
    a.put("bond", bond);
    a.put("gid_a", ga);
    a.put("gid_b", gb);
  }
  a.put_scalar("loading_state", loading_, "1");
  a.put_scalar("energy_released", released_, "J");
  a.put_scalar("clock_step", step_);
  a.put_scalar("clock_time", time_, "s");
  a.put_scalar("started", started_);
  a.put_scalar("clock_set", clock_set_);
  save_records(a);
}

void BondedHertzMindlinLaw::load(const StateArchive& a) {
  auto same = [&](std::size_t n, std::initializer_list<std::size_t> sizes, const char* what) {
    for (std::size_t m : sizes)
      if (m != n)
        throw Error(a.description() + ": " + what + " arrays of different lengths");
  };
  {
    ArchiveScope s(a, "bonds");
    const auto ga = a.get_array<GlobalId>("gid_a");
    const auto gb = a.get_array<GlobalId>("gid_b");
    const auto radius = a.get_array<double>("radius");
    const auto area = a.get_array<double>("area");
    const auto inertia = a.get_array<double>("inertia");
    const auto polar = a.get_array<double>("polar");
    const auto kn = a.get_array<double>("kn");
    const auto ks = a.get_array<double>("ks");
    const auto sc = a.get_array<double>("sigma_c");
    const auto tc = a.get_array<double>("tau_c");
    // Checkpoints older than the moment-contribution factor have β̄ = 1.
    const auto mf = a.contains("moment_factor") ? a.get_array<double>("moment_factor")
                                                : std::vector<double>(ga.size(), 1.0);
    const auto fn = a.get_array<double>("fn");
    const auto fs = a.get_array<Vec3>("fs");
    const auto mt = a.get_array<double>("mt");
    const auto mb = a.get_array<Vec3>("mb");
    const auto nn = a.get_array<Vec3>("n");
    const auto state = a.get_array<std::uint8_t>("state");
    const std::size_t n = ga.size();
    std::vector<std::uint32_t> serial(n);
    std::iota(serial.begin(), serial.end(), std::uint32_t{0});
    if (a.contains("serial"))
      serial = a.get_array<std::uint32_t>("serial");
    same(n,
         {gb.size(), radius.size(), area.size(), inertia.size(), polar.size(), kn.size(), ks.size(),
          sc.size(), tc.size(), mf.size(), fn.size(), fs.size(), mt.size(), mb.size(), nn.size(),
          state.size(), serial.size()},
         "bond");
    bonds_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (state[k] > 2)
        throw Error(a.description() + ": bond " + std::to_string(k) + " has an unknown state");
      Bond& b = bonds_[k];
      b.serial = serial[k];
      b.gid_a = ga[k];
      b.gid_b = gb[k];
      b.radius = radius[k];
      b.area = area[k];
      b.inertia = inertia[k];
      b.polar = polar[k];
      b.kn = kn[k];
      b.ks = ks[k];
      b.sigma_c = sc[k];
      b.tau_c = tc[k];
      b.moment_factor = mf[k];
      b.fn = fn[k];
      b.fs = fs[k];
      b.mt = mt[k];
      b.mb = mb[k];
      b.n = nn[k];
      b.state = static_cast<BondState>(state[k]);
    }
  }
  {
    ArchiveScope s(a, "pending_events");
    const auto step = a.get_array<std::uint64_t>("step");
    const auto time = a.get_array<double>("time");
    const auto pos = a.get_array<Vec3>("position");
    const auto mode = a.get_array<std::uint8_t>("mode");
    const auto sigma = a.get_array<double>("sigma");
    const auto tau = a.get_array<double>("tau");
    const auto loading = a.get_array<double>("loading");
    const auto energy = a.get_array<double>("energy");
    const auto bond = a.get_array<std::uint32_t>("bond");
    const auto ga = a.get_array<GlobalId>("gid_a");
    const auto gb = a.get_array<GlobalId>("gid_b");
    const std::size_t n = step.size();
    same(n,
         {time.size(), pos.size(), mode.size(), sigma.size(), tau.size(), loading.size(),
          energy.size(), bond.size(), ga.size(), gb.size()},
         "bond event");
    events_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      events_[k] = BondFailureEvent{step[k],  time[k], pos[k],     static_cast<BondState>(mode[k]),
                                    sigma[k], tau[k],  loading[k], energy[k],
                                    bond[k],  ga[k],   gb[k]};
  }
  loading_ = a.get_scalar<double>("loading_state");
  released_ = a.get_scalar<double>("energy_released");
  step_ = a.get_scalar<std::size_t>("clock_step");
  time_ = a.get_scalar<double>("clock_time");
  started_ = a.get_scalar<bool>("started");
  clock_set_ = a.get_scalar<bool>("clock_set");
  load_records(a);
}

BondCounts BondedHertzMindlinLaw::counts() const {
  BondCounts c;
  for (const Bond& b : bonds_) {
    c.intact += b.state == BondState::intact;
    c.broken_normal += b.state == BondState::broken_normal;
    c.broken_shear += b.state == BondState::broken_shear;
  }
  return c;
}

void BondedHertzMindlinLaw::compute(const Particles& p, const Domain& domain,
                                    const MaterialTable& materials, PairList& pairs, double dt,
                                    std::span<PairOutput> out, EnergyTally& dissipated) {
  if (split(pairs, dt))
    compute_split(p, domain, materials, pairs, dt, out, dissipated);
  else
    contact_.compute(p, domain, materials, pairs, dt, out, dissipated);
}

void BondedHertzMindlinLaw::compute_and_assign(Particles& p, const Domain& domain,
                                               const MaterialTable& materials, PairList& pairs,
                                               double dt, std::span<PairOutput> out,
                                               EnergyTally& dissipated) {
  if (split(pairs, dt)) {
    compute_split(p, domain, materials, pairs, dt, out, dissipated);
    assign_pair_forces(pairs, out, p);
  } else {
    contact_.compute_and_assign(p, domain, materials, pairs, dt, out, dissipated);
  }
}

bool BondedHertzMindlinLaw::split(PairList& pairs, double dt) {
  if (started_ && !clock_set_) {
    ++step_;
    time_ += dt;
  }
  started_ = true;
  clock_set_ = false;

  // Pairs without a bond go through the unbonded law's vectorised kernel,
  // pairs with one through the kernel below; both in place, each on its index
  // list.
  const std::size_t np = pairs.size();
  if (pairs.touching.size() != np)
    pairs.set_touching_unknown();
  bonded_.clear();
  free_.clear();
  if (pair_effects()) {
    // The effects' pairs (with a record, or all) join the bonded ones.
    compact_records(pairs);
    const bool all = effects_->pair_scope() == PairScope::all;
    for (std::size_t q = 0; q < np; ++q) {
      const PairState& st = pairs.state[q];
      (all || st.bond >= 0 || st.effect >= 0 ? bonded_ : free_)
          .push_back(static_cast<std::uint32_t>(q));
    }
    return !bonded_.empty();
  }
  for (std::size_t q = 0; q < np; ++q)
    (pairs.state[q].bond >= 0 ? bonded_ : free_).push_back(static_cast<std::uint32_t>(q));
  return !bonded_.empty();
}

bool BondedHertzMindlinLaw::pair_effects() const {
  return effects_ && effects_->any_pair_effect();
}

// The scalar kernel without the effects' hooks (the lanes' reference) is
// compiled here, the one with them in bonded_law_effects.cc: in one file, the
// second call site of hertz::force made the compiler stop inlining it into
// this kernel.
extern template void BondedHertzMindlinLaw::compute_scalar<true>(const Particles&, const Domain&,
                                                                 const MaterialTable&, PairList&,
                                                                 double, std::span<PairOutput>,
                                                                 EnergyTally&);

void BondedHertzMindlinLaw::compute_split(const Particles& p, const Domain& domain,
                                          const MaterialTable& materials, PairList& pairs,
                                          double dt, std::span<PairOutput> out,
                                          EnergyTally& dissipated) {
  if (!free_.empty())
    contact_.compute_subset(p, domain, materials, pairs, free_, dt, out, dissipated);
  if (pair_effects())
    compute_scalar<true>(p, domain, materials, pairs, dt, out, dissipated);
  else if (scalar_reference_)
    compute_scalar<false>(p, domain, materials, pairs, dt, out, dissipated);
  else
    compute_lanes(p, domain, materials, pairs, dt, out, dissipated);
}

void BondedHertzMindlinLaw::compute_lanes(const Particles& p, const Domain& domain,
                                          const MaterialTable& materials, PairList& pairs,
                                          double dt, std::span<PairOutput> out,
                                          EnergyTally& dissipated) {
  failures_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  // The chunks of the scalar pair loop (for_each_pair_of), so the same energy sums.
  const BondLaneArgs args{pair_kernel_args(p, materials, pairs, bonded_.data(), bonded_.size(), dt,
                                           out, constants_, partial_),
                          p.id.data(), bonds_.data(), &domain, &failures_};
  bond_lane_forces(args, contact_.kernel_isa());
  for (const EnergyTally& e : partial_)
    dissipated += e;
  take_failures(domain, dt);
}

void BondedHertzMindlinLaw::take_failures(const Domain& domain, double dt) {
  // Events in pair order, whatever thread found them.
  std::vector<BondFailure> found;
  for (auto& f : failures_) {
    found.insert(found.end(), f.begin(), f.end());
    f.clear();
  }
  std::sort(found.begin(), found.end(),
            [](const BondFailure& a, const BondFailure& b) { return a.pair < b.pair; });
  for (const BondFailure& f : found) {
    BondFailureEvent ev;
    ev.step = step_;
    ev.time = time_;
    ev.position = domain.any_periodic() ? domain.wrap(f.position) : f.position;
    ev.mode = f.mode;
    ev.sigma = f.stresses.sigma;
    ev.tau = f.stresses.tau;
    ev.loading = loading_;
    // What leaves with the bond: its energy at the step's start plus the half
    // of the step's work the grains did against it (velocity Verlet's half
    // kick with the force it last applied), F_start F_end / (2k) for a spring.
    ev.energy = parallel_bond::strain_energy(f.start) -
                0.5 * dt *
                    (dot(parallel_bond::force_on_b(f.start), f.v_rel) +
                     dot(parallel_bond::moment_on_b(f.start), f.spin_rel));
    ev.bond = bonds_[f.bond].serial;
    ev.gid_a = f.start.gid_a;
    ev.gid_b = f.start.gid_b;
    released_ += ev.energy;
    events_.push_back(ev);
  }
}

ExactSum BondedHertzMindlinLaw::strain_energy(const Particles& p, const Domain& domain,
                                              const MaterialTable& materials,
                                              const PairList& pairs) const {
  // Over the list's bonds, not the store: a rank's store also holds bonds of
  // pairs another rank computes (distributed/exchange.h).
  ExactSum e = contact_.strain_energy(p, domain, materials, pairs);
  for (const PairState& s : pairs.state)
    if (s.bond >= 0)
      e += parallel_bond::strain_energy(bonds_[static_cast<std::size_t>(s.bond)]);
  if (!records_.empty())
    add_effects_strain_energy(pairs, e);
  return e;
}

// Stable step of the bonds. With q = (sqrt(m) u, sqrt(I) θ) per particle, the
// bonds' stiffness is a symmetric matrix of 3x3 blocks; by the block Gershgorin
// theorem its largest eigenvalue is at most the largest row sum of the spectral
// norms of the blocks, each divided by sqrt of the two inertias. Per bond, with
// k_t = max(k̄n, k̄s) Ā, k_r = max(k̄n Ī, k̄s J̄), k_c = k̄s Ā and branch lengths
// l_i, l_j (only the shear springs couple translation and rotation):
//   row u_i:  k_t/m_i + k_t/sqrt(m_i m_j) + k_c l_i/sqrt(m_i I_i) + k_c l_j/sqrt(m_i I_j)
//   row θ_i: (k_r + k_c l_i²)/I_i + (k_r + k_c l_i l_j)/sqrt(I_i I_j)
//            + k_c l_i/sqrt(I_i m_i) + k_c l_i/sqrt(I_i m_j).
// For two equal spheres in tension this is exactly k/m* (tight). The Hertz
// stiffness of a bonded contact is covered separately by the Rayleigh step.
double max_bond_stiffness_per_mass(const Particles& p, const PairList& pairs,
                                   std::span<const Bond> store, std::span<const Bond> more) {
  const std::size_t n = p.size();
  std::vector<double> row_u(n, 0.0), row_t(n, 0.0);
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const std::int32_t bi = pairs.state[q].bond;
    if (bi < 0)
      continue;
    const auto k = static_cast<std::size_t>(bi);
    const Bond& b = k < store.size() ? store[k] : more[k - store.size()];
    if (!b.intact())
      continue;
    const std::uint32_t i = pairs.i[q], j = pairs.j[q];
    const double kt = std::max(b.kn, b.ks) * b.area;
    const double kr = std::max(b.kn * b.inertia, b.ks * b.polar);
    const double kc = b.ks * b.area;
    // Branch lengths to the contact point; the radii bound them well enough
    // for a gap or overlap much smaller than the spheres.
    const double li = p.radius[i], lj = p.radius[j];
    const double mi = p.mass[i], mj = p.mass[j], ii = p.inertia[i], ij = p.inertia[j];
    row_u[i] += kt / mi + kt / std::sqrt(mi * mj) + kc * li / std::sqrt(mi * ii) +
                kc * lj / std::sqrt(mi * ij);
    row_u[j] += kt / mj + kt / std::sqrt(mi * mj) + kc * lj / std::sqrt(mj * ij) +
                kc * li / std::sqrt(mj * ii);
    row_t[i] += (kr + kc * li * li) / ii + (kr + kc * li * lj) / std::sqrt(ii * ij) +
                kc * li / std::sqrt(ii * mi) + kc * li / std::sqrt(ii * mj);
    row_t[j] += (kr + kc * lj * lj) / ij + (kr + kc * li * lj) / std::sqrt(ii * ij) +
                kc * lj / std::sqrt(ij * mj) + kc * lj / std::sqrt(ij * mi);
  }
  double k = 0;
  for (std::size_t a = 0; a < n; ++a)
    k = std::max({k, row_u[a], row_t[a]});
  return k;
}

void write_bond_events_header(std::ostream& out) {
  out << "step,time,x,y,z,mode,sigma,tau,loading,energy,bond,gid_a,gid_b\n";
}

void write_bond_event_row(std::ostream& out, const BondFailureEvent& e) {
  const auto old = out.precision(std::numeric_limits<double>::max_digits10);
  out << e.step << ',' << e.time << ',' << e.position.x << ',' << e.position.y << ','
      << e.position.z << ',' << to_string(e.mode) << ',' << e.sigma << ',' << e.tau << ','
      << e.loading << ',' << e.energy << ',' << e.bond << ',' << e.gid_a << ',' << e.gid_b << '\n';
  out.precision(old);
}

void write_bond_events_csv(const std::filesystem::path& path,
                           std::span<const BondFailureEvent> events) {
  write_atomically(path, [&](std::ostream& out) {
    write_bond_events_header(out);
    for (const BondFailureEvent& e : events)
      write_bond_event_row(out, e);
  });
}

namespace {

// The cell data of a bonds .vtu, in the order written; the .pvtu takes its
// headers from here too.
struct BondArray {
  PvtuArray head;
  void (*print)(std::ostream&, const Bond&);
};
const BondArray bond_arrays[] = {
    {{"Int32", "state", 1}, [](std::ostream& o, const Bond& b) { o << static_cast<int>(b.state); }},
    {{"Float64", "radius", 1}, [](std::ostream& o, const Bond& b) { o << b.radius; }},
    {{"Float64", "normal_force", 1}, [](std::ostream& o, const Bond& b) { o << b.fn; }},
    {{"Float64", "shear_force", 1},
     [](std::ostream& o, const Bond& b) { o << std::sqrt(norm2(b.fs)); }},
    {{"Float64", "sigma", 1},
     [](std::ostream& o, const Bond& b) { o << parallel_bond::stresses(b).sigma; }},
    {{"Float64", "tau", 1},
     [](std::ostream& o, const Bond& b) { o << parallel_bond::stresses(b).tau; }},
    {{"UInt64", "gid_a", 1}, [](std::ostream& o, const Bond& b) { o << b.gid_a; }},
    {{"UInt64", "gid_b", 1}, [](std::ostream& o, const Bond& b) { o << b.gid_b; }},
};

bool selected(const Bond& b, BondSelection which) {
  switch (which) {
  case BondSelection::intact:
    return b.intact();
  case BondSelection::broken:
    return !b.intact();
  case BondSelection::all:
    break;
  }
  return true;
}

} // namespace

void write_bonds_vtu(const std::filesystem::path& path, const Particles& p, const Domain& domain,
                     const BondCarrier& law, BondSelection which) {
  std::unordered_map<GlobalId, std::size_t> index;
  index.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    index.emplace(p.id[k], k);
  struct Line {
    Vec3 a, b;
    const Bond* bond;
  };
  std::vector<Line> lines;
  lines.reserve(law.bonds().size());
  for (const Bond& b : law.bonds()) {
    if (!selected(b, which))
      continue;
    const auto ia = index.find(b.gid_a), ib = index.find(b.gid_b);
    if (ia == index.end() || ib == index.end())
      continue;
    const Vec3 xa = p.x[ia->second];
    lines.push_back({xa, xa + domain.minimum_image(p.x[ib->second] - xa), &b});
  }
  write_atomically(path, [&](std::ostream& out) {
    out.precision(std::numeric_limits<double>::max_digits10);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n"
        << "<Piece NumberOfPoints=\"" << 2 * lines.size() << "\" NumberOfCells=\"" << lines.size()
        << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
           "format=\"ascii\">\n";
    for (const Line& l : lines)
      out << l.a.x << ' ' << l.a.y << ' ' << l.a.z << ' ' << l.b.x << ' ' << l.b.y << ' ' << l.b.z
          << '\n';
    out << "</DataArray>\n</Points>\n<Cells>\n"
        << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < lines.size(); ++k)
      out << 2 * k << ' ' << 2 * k + 1 << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < lines.size(); ++k)
      out << 2 * (k + 1) << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < lines.size(); ++k)
      out << "3\n"; // VTK_LINE
    out << "</DataArray>\n</Cells>\n<CellData Scalars=\"state\">\n";
    for (const BondArray& a : bond_arrays) {
      out << "<DataArray type=\"" << a.head.type << "\" Name=\"" << a.head.name
          << "\" format=\"ascii\">\n";
      for (const Line& l : lines) {
        a.print(out, *l.bond);
        out << '\n';
      }
      out << "</DataArray>\n";
    }
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_bonds_pvtu(const std::filesystem::path& path, const std::vector<std::string>& pieces) {
  std::vector<PvtuArray> heads;
  for (const BondArray& a : bond_arrays)
    heads.push_back(a.head);
  write_pvtu(path, heads, true, pieces);
}

} // namespace cemdem
