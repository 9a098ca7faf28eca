#pragma once
// A rigid, infinite planar wall moving with a prescribed velocity.
//
// Particles touch it through the Hertz–Mindlin law with R* = R and m* = m
// (the wall is infinitely massive and flat). Its shear history is kept per
// particle global id, sorted, so it survives re-sorting of the particles.

#include "dem/boundary.h"
#include "dem/hertz_mindlin.h"

#include <memory>
#include <vector>

namespace cemdem {

class PlaneWall : public Boundary {
public:
  // `normal` points into the region where the particles are.
  PlaneWall(std::string name, const Vec3& point, const Vec3& normal, std::uint16_t material,
            const Vec3& velocity = {});

  std::string name() const override { return name_; }
  void add_forces(Particles& p, const MaterialTable& materials, double dt,
                  EnergyTally& dissipated) override;
  void advance(double time, double dt) override;
  Vec3 force() const override { return force_; }
  double work() const override { return work_; }
  double strain_energy(const Particles& p, const MaterialTable& materials) const override;
  std::size_t contacts() const override { return history_.size(); }

  const Vec3& point() const { return point_; }
  const Vec3& normal() const { return normal_; }
  const Vec3& velocity() const { return velocity_; }
  void set_velocity(const Vec3& v) { velocity_ = v; }
  void set_point(const Vec3& x) { point_ = x; }

private:
  struct Contact {
    GlobalId id;
    ShearHistory shear;
    double overlap;
    std::uint16_t material;
    double radius;
  };

  std::string name_;
  Vec3 point_, normal_, velocity_;
  std::uint16_t material_;
  Vec3 force_;
  double work_ = 0;
  std::vector<Contact> history_; // sorted by id
};

} // namespace cemdem

namespace cemdem {
class ParameterSet;

// Subsection "Walls": up to `max_walls` planar walls, each a point, an inward
// normal and a velocity.
void declare_plane_wall_parameters(ParameterSet& prm, int max_walls = 6);
std::vector<std::unique_ptr<PlaneWall>> parse_plane_wall_parameters(ParameterSet& prm,
                                                                    std::uint16_t material);
} // namespace cemdem
