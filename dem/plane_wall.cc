#include "dem/plane_wall.h"

#include "dem/error.h"

#include <algorithm>

namespace cemdem {

PlaneWall::PlaneWall(std::string name, const Vec3& point, const Vec3& normal,
                     std::uint16_t material, const Vec3& velocity)
    : name_(std::move(name)), point_(point), velocity_(velocity), material_(material) {
  const double len = norm(normal);
  if (!(len > 0))
    throw Error("wall '" + name_ + "': the normal must be a non-zero vector");
  normal_ = normal / len;
}

void PlaneWall::add_forces(Particles& p, const MaterialTable& materials, double dt,
                           EnergyTally& dissipated) {
  std::vector<Contact> now;
  Vec3 total;
  double power = 0;
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double r = p.radius[k];
    const double dist = dot(p.x[k] - point_, normal_);
    const double overlap = r - dist;
    if (overlap <= 0)
      continue;
    // Wall is body a, the particle body b: the normal points from wall to particle.
    const Vec3 branch = -(r - 0.5 * overlap) * normal_;
    ContactKinematics kin;
    kin.n = normal_;
    kin.overlap = overlap;
    kin.r_eff = r;
    kin.m_eff = p.mass[k];
    kin.v_rel = p.v[k] + cross(p.w[k], branch) - velocity_;
    kin.twist_rate = 0.5 * dot(p.w[k], normal_);

    Contact c{p.id[k], {}, overlap, p.material[k], r};
    auto old = std::lower_bound(history_.begin(), history_.end(), c.id,
                                [](const Contact& a, GlobalId id) { return a.id < id; });
    if (old != history_.end() && old->id == c.id)
      c.shear = old->shear;

    const ContactResult res =
        hertz::force(kin, materials.pair(material_, p.material[k]), dt, c.shear);
    p.f[k] += res.force;
    p.t[k] += cross(branch, res.force);
    total -= res.force;
    power += dot(res.force, velocity_);
    dissipated.damping += res.dissipated_damping;
    dissipated.friction += res.dissipated_friction;
    now.push_back(c);
  }
  std::sort(now.begin(), now.end(), [](const Contact& a, const Contact& b) { return a.id < b.id; });
  history_.swap(now);
  force_ = total;
  work_ += power * dt;
}

void PlaneWall::advance(double, double dt) { point_ += dt * velocity_; }

double PlaneWall::strain_energy(const Particles&, const MaterialTable& materials) const {
  double e = 0;
  for (const Contact& c : history_) {
    const PairMaterial& m = materials.pair(material_, c.material);
    e += hertz::normal_energy(m, c.radius, c.overlap) +
         hertz::shear_energy(m, c.radius, c.overlap, c.shear.fs);
  }
  return e;
}

} // namespace cemdem

#include "dem/parameters.h"

namespace cemdem {

void declare_plane_wall_parameters(ParameterSet& prm, int max_walls) {
  Subsection s(prm, "Walls");
  prm.declare_integer("number of walls", 0, 0, max_walls,
                      "How many of the planar walls below are present [-].");
  for (int w = 1; w <= max_walls; ++w) {
    Subsection sw(prm, "Wall " + std::to_string(w));
    prm.declare_doubles("point", "0, 0, 0", -1e300, 1e300, "A point of the plane (x, y, z) [m].");
    prm.declare_doubles("normal", "0, 0, 1", -1e300, 1e300,
                        "Normal (x, y, z) pointing towards the particles [-]; normalised.");
    prm.declare_doubles("velocity", "0, 0, 0", -1e300, 1e300,
                        "Prescribed velocity of the wall (x, y, z) [m/s].");
  }
}

std::vector<std::unique_ptr<PlaneWall>> parse_plane_wall_parameters(ParameterSet& prm,
                                                                    std::uint16_t material) {
  Subsection s(prm, "Walls");
  std::vector<std::unique_ptr<PlaneWall>> walls;
  const long n = prm.get_integer("number of walls");
  for (long w = 1; w <= n; ++w) {
    Subsection sw(prm, "Wall " + std::to_string(w));
    const Vec3 normal = prm.get_vec3("normal");
    if (!(norm(normal) > 0))
      prm.fail("normal", "the normal must be a non-zero vector");
    walls.push_back(std::make_unique<PlaneWall>("wall" + std::to_string(w), prm.get_vec3("point"),
                                                normal, material, prm.get_vec3("velocity")));
  }
  return walls;
}

} // namespace cemdem
