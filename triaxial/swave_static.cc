#include "triaxial/swave_static.h"

#include "base/error.h"
#include "dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

namespace cemdem {

void damped_steps(Simulation& sim, std::size_t steps, double keep,
                  const std::function<void()>& step,
                  const std::function<Vec3(std::size_t)>& reference) {
  Particles& p = sim.particles;
  for (std::size_t s = 0; s < steps; ++s) {
    step();
    for (std::size_t q = 0; q < p.size(); ++q) {
      const Vec3 ref = reference ? reference(q) : Vec3{};
      p.v[q] = ref + keep * (p.v[q] - ref);
      p.w[q] *= keep;
    }
  }
}

namespace {

struct RunResult {
  std::unordered_map<GlobalId, Vec3> moved; // displacement of each region grain [m]
  Tensor3 sum{};                            // Σ w f ⊗ l over the region's pairs [N m]
};

// The region's grains, by global id.
std::unordered_set<GlobalId> region_ids(const Particles& p, double z0, double z1, double radius) {
  std::unordered_set<GlobalId> ids;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.x[k].z >= z0 && p.x[k].z <= z1 && std::hypot(p.x[k].x, p.x[k].y) <= radius)
      ids.insert(p.id[k]);
  return ids;
}

Tensor3 region_pair_sum(const Simulation& sim, const std::unordered_set<GlobalId>& ids) {
  Tensor3 s{};
  const Particles& p = sim.particles;
  const PairList& pl = sim.pairs();
  const auto out = sim.pair_output();
  for (std::size_t q = 0; q < pl.size() && q < out.size(); ++q) {
    const double w = 0.5 * (static_cast<double>(ids.count(p.id[pl.i[q]])) +
                            static_cast<double>(ids.count(p.id[pl.j[q]])));
    if (w == 0)
      continue;
    const Vec3& f = out[q].force;
    const Vec3 l = sim.domain.minimum_image(p.x[pl.j[q]] - p.x[pl.i[q]]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        s[a][b] += w * f[a] * l[b];
  }
  return s;
}

// Solves A x = b for a symmetric positive definite 3 x 3 A (Cramer).
Vec3 solve3(const Tensor3& A, const Vec3& b) {
  auto det = [](const Tensor3& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(A);
  Vec3 x{};
  for (int c = 0; c < 3; ++c) {
    Tensor3 m = A;
    for (int r = 0; r < 3; ++r)
      m[r][c] = b[r];
    x[c] = det(m) / d;
  }
  return x;
}

// Least-squares gradient ∇u[a][b] = ∂u_a/∂x_b of displacements u at positions
// x, about their means: u(x) = ū + ∇u (x - x̄).
Tensor3 displacement_gradient(const std::vector<std::pair<Vec3, Vec3>>& pts) {
  Vec3 xm{}, um{};
  for (const auto& [x, u] : pts) {
    xm += x;
    um += u;
  }
  xm *= 1.0 / static_cast<double>(pts.size());
  um *= 1.0 / static_cast<double>(pts.size());
  Tensor3 xx{}, xu{}; // xu[a][b] = Σ d_b (u_a - ū_a)
  for (const auto& [x, u] : pts) {
    const Vec3 d = x - xm, du = u - um;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        xx[a][b] += d[a] * d[b];
        xu[a][b] += du[a] * d[b];
      }
  }
  Tensor3 g{};
  for (int a = 0; a < 3; ++a) {
    const Vec3 row = solve3(xx, {xu[a][0], xu[a][1], xu[a][2]});
    for (int b = 0; b < 3; ++b)
      g[a][b] = row[b];
  }
  return g;
}

} // namespace

namespace {

// The grains within a grip's thickness of either end at the start, by id:
// their start heights [m] and Particles::fixed, on every rank.
struct Grip {
  double z0;
  std::uint8_t fixed;
};

std::unordered_map<GlobalId, Grip> share_grips(ProbeSystem& sys, const Simulation* whole, double lo,
                                               double hi) {
  std::vector<GlobalId> ids;
  std::vector<double> at; // start heights, then the fixed flags
  if (whole) {
    const Particles& p = whole->particles;
    std::vector<double> fixed;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.x[k].z < lo || p.x[k].z > hi) {
        ids.push_back(p.id[k]);
        at.push_back(p.x[k].z);
        fixed.push_back(p.fixed[k]);
      }
    at.insert(at.end(), fixed.begin(), fixed.end());
  }
  sys.share(ids);
  sys.share(at);
  std::unordered_map<GlobalId, Grip> grips;
  grips.reserve(ids.size());
  for (std::size_t q = 0; q < ids.size(); ++q)
    grips.emplace(ids[q], Grip{at[q], static_cast<std::uint8_t>(at[ids.size() + q])});
  return grips;
}

// G, ρ and Vs of the region `ids` of volume [m^3] from the two runs, on the
// whole state they started from.
StaticShear static_modulus(const Simulation& whole, const std::unordered_set<GlobalId>& ids,
                           const RunResult& sheared, const RunResult& still, double volume) {
  StaticShear o;
  const Particles& w = whole.particles;
  double mass = 0;
  std::vector<std::pair<Vec3, Vec3>> pts; // (position, displacement)
  for (std::size_t k = 0; k < w.size(); ++k)
    if (ids.count(w.id[k])) {
      pts.emplace_back(w.x[k], sheared.moved.at(w.id[k]) - still.moved.at(w.id[k]));
      mass += w.mass[k];
    }
  const Tensor3 grad = displacement_gradient(pts);
  o.strain = grad[0][2] + grad[2][0];
  o.grains = pts.size();
  const double ds =
      -0.5 * ((sheared.sum[0][2] + sheared.sum[2][0]) - (still.sum[0][2] + still.sum[2][0]));
  o.modulus = o.strain != 0 ? ds / (volume * o.strain) : 0.0;
  o.density = mass / volume;
  o.vs = o.modulus > 0 ? std::sqrt(o.modulus / o.density) : 0.0;
  return o;
}

} // namespace

StaticShear run_static_shear(ProbeSystem& sys, double z_bottom, double z_top, double cell_radius,
                             const StaticShearSettings& s, const std::function<void()>& step,
                             const std::function<void()>& restore) {
  Simulation& sim = sys.sim();
  Particles& p = sim.particles;
  const double z_mid = 0.5 * (z_bottom + z_top);
  const double lo = z_bottom + s.grip, hi = z_top - s.grip;
  std::unordered_set<GlobalId> ids;
  std::vector<double> region{0.0}; // grains in the region
  if (const Simulation* whole = sys.whole()) {
    ids = region_ids(whole->particles, lo + s.clearance, hi - s.clearance, s.region * cell_radius);
    region[0] = static_cast<double>(ids.size());
  }
  sys.share(region);
  if (region[0] < 10)
    throw Error("static shear: " + std::to_string(static_cast<std::size_t>(region[0])) +
                " grains in the measuring region; at least 10 are needed");
  const double dt = sim.time_step();
  const auto half = static_cast<std::size_t>(std::ceil(0.5 * s.time / dt));
  const double keep = std::exp(-10.0 * dt / s.time);

  // The displacements and the pair sum are read from the whole state (rank
  // 0's); every rank moves its own grains.
  auto run = [&](double gamma) {
    const Simulation* whole = sys.whole();
    std::unordered_map<GlobalId, Vec3> x0;
    if (whole)
      for (std::size_t k = 0; k < whole->particles.size(); ++k)
        if (ids.count(whole->particles.id[k]))
          x0[whole->particles.id[k]] = whole->particles.x[k];
    const std::unordered_map<GlobalId, Grip> grips = share_grips(sys, whole, lo, hi);
    const double rate = gamma / (static_cast<double>(half) * dt); // [1/s]
    // By the start height: a neighbor-list rebuild may re-sort the particles.
    auto gripped = [&](std::size_t k) { return grips.count(p.id[k]) > 0; };
    auto set_grips = [&](double r) {
      for (std::size_t k = 0; k < p.size(); ++k)
        if (auto it = grips.find(p.id[k]); it != grips.end()) {
          p.fixed[k] = 1;
          p.v[k] = {r * (it->second.z0 - z_mid), 0, 0};
          p.w[k] = {};
        }
    };
    for (std::size_t k = 0; k < p.size(); ++k)
      if (!gripped(k))
        p.v[k] += Vec3{rate * (p.x[k].z - z_mid), 0, 0};
    auto held = [&](double r) {
      return [&, r] {
        set_grips(r);
        step();
      };
    };
    damped_steps(sim, half, keep, held(rate), [&](std::size_t k) {
      return gripped(k) ? p.v[k] : Vec3{rate * (p.x[k].z - z_mid), 0, 0};
    });
    damped_steps(sim, half, keep, held(0.0),
                 [&](std::size_t k) { return gripped(k) ? p.v[k] : Vec3{}; });
    for (std::size_t k = 0; k < p.size(); ++k)
      if (auto it = grips.find(p.id[k]); it != grips.end())
        p.fixed[k] = it->second.fixed;
    RunResult r;
    if (const Simulation* end = sys.whole()) {
      const Particles& e = end->particles;
      for (std::size_t k = 0; k < e.size(); ++k)
        if (ids.count(e.id[k]))
          r.moved[e.id[k]] = e.x[k] - x0.at(e.id[k]);
      r.sum = region_pair_sum(*end, ids);
    }
    return r;
  };

  const RunResult sheared = run(s.strain);
  restore();
  const RunResult still = run(0.0);
  restore();

  StaticShear o;
  std::vector<double> found(5, 0.0); // strain, modulus, density, vs, grains
  if (const Simulation* whole = sys.whole()) {
    const double radius = s.region * cell_radius;
    o = static_modulus(*whole, ids, sheared, still,
                       std::numbers::pi * radius * radius * (hi - lo - 2 * s.clearance));
    found = {o.strain, o.modulus, o.density, o.vs, static_cast<double>(o.grains)};
  }
  sys.share(found);
  o.strain = found[0];
  o.modulus = found[1];
  o.density = found[2];
  o.vs = found[3];
  o.grains = static_cast<std::size_t>(found[4]);
  return o;
}

StaticShear run_static_shear(Simulation& sim, double z_bottom, double z_top, double cell_radius,
                             const StaticShearSettings& s, const std::function<void()>& step,
                             const std::function<void()>& restore) {
  SerialProbeSystem sys(sim);
  return run_static_shear(sys, z_bottom, z_top, cell_radius, s, step, restore);
}

} // namespace cemdem
