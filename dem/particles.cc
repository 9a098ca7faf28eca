#include "dem/particles.h"

#include <algorithm>
#include <numbers>

namespace cemdem {

std::size_t Particles::add(GlobalId gid, const Vec3& pos, double r, double density,
                           std::uint16_t mat, const Vec3& vel, const Vec3& omega) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  id.push_back(gid);
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(omega);
  f.push_back({});
  t.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(mat);
  fixed.push_back(0);
  if (!ghost.empty())
    ghost.push_back(0);
  return id.size() - 1;
}

namespace {
template <typename T>
void permute(std::vector<T>& a, std::span<const std::size_t> new_to_old) {
  std::vector<T> b(new_to_old.size());
  for (std::size_t i = 0; i < new_to_old.size(); ++i)
    b[i] = a[new_to_old[i]];
  a.swap(b);
}
} // namespace

void Particles::reorder(std::span<const std::size_t> new_to_old) {
  permute(id, new_to_old);
  permute(x, new_to_old);
  permute(v, new_to_old);
  permute(w, new_to_old);
  permute(f, new_to_old);
  permute(t, new_to_old);
  permute(radius, new_to_old);
  permute(mass, new_to_old);
  permute(inertia, new_to_old);
  permute(material, new_to_old);
  permute(fixed, new_to_old);
  if (!ghost.empty())
    permute(ghost, new_to_old);
}

void Particles::zero_forces() {
  std::fill(f.begin(), f.end(), Vec3{});
  std::fill(t.begin(), t.end(), Vec3{});
}

std::size_t Particles::find(GlobalId gid) const {
  return static_cast<std::size_t>(std::find(id.begin(), id.end(), gid) - id.begin());
}

GlobalId Particles::next_free_id() const {
  return id.empty() ? 0 : *std::max_element(id.begin(), id.end()) + 1;
}

} // namespace cemdem
