// End caps and enclosed volume.
//
// The lateral surface is closed by two flat caps, each a fan of triangles from
// the centroid c of its ring to the ring edges. The enclosed volume follows from
// the divergence theorem, V = 1/3 oint x.n dA: on a bilinear cell the integrand
// x.(x_xi cross x_eta) has degree 2 per direction, so 2x2 Gauss is exact; on a
// flat triangle it is (1/6) p0.(p1 x p2).
//
// When the pressure also acts on the caps (a closed vessel), each fan triangle
// carries p n A, a third at each corner; the third at the centroid is passed to
// the ring nodes in equal shares. Since c is the mean of the ring nodes, this
// transfer preserves force and moment exactly, and with the exact integration
// on the cells the net force and moment of the pressure on the closed surface
// vanish to round-off (oint n dA = 0, oint x cross n dA = 0).
#include "gauss_points.h"
#include "internal.h"

namespace cemdem::membrane {

namespace {
inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

// Orientation: the ring index i runs counter-clockwise seen from +z, so the fan
// (c, x_i, x_{i+1}) has normal +z: outward on the top cap, inward on the bottom.
void Membrane::Impl::add_cap_pressure(const std::vector<Vec3>& pos, double p,
                                      std::vector<Vec3>& f) const {
  if (p == 0.0)
    return;
  for (unsigned int ring = 0; ring < 2; ++ring) {
    const unsigned int j = ring == 0 ? 0 : n_along;
    const double sign = ring == 0 ? -1.0 : 1.0;
    Vec3 c{0, 0, 0};
    for (unsigned int i = 0; i < n_around; ++i)
      for (int d = 0; d < 3; ++d)
        c[d] += pos[node(i, j)][d] / n_around;
    Vec3 to_centroid{0, 0, 0};
    for (unsigned int i = 0; i < n_around; ++i) {
      const unsigned int a = node(i, j), b = node(i + 1, j);
      const Vec3 nA = cross(sub(pos[a], c), sub(pos[b], c)); // 2 A n (up to sign)
      for (int d = 0; d < 3; ++d) {
        const double third = sign * p * nA[d] / 6.0;
        f[a][d] -= third;
        f[b][d] -= third;
        to_centroid[d] += third;
      }
    }
    for (unsigned int i = 0; i < n_around; ++i)
      for (int d = 0; d < 3; ++d)
        f[node(i, j)][d] -= to_centroid[d] / n_around;
  }
}

namespace {

namespace baseline {
#include "volume_kernel.inc"
} // namespace baseline

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
#include "volume_kernel.inc"
} // namespace avx2
#pragma GCC pop_options

} // namespace

double Membrane::Impl::volume(const std::vector<Vec3>& pos) const {
  double vol =
      use_avx2(isa) ? avx2::lateral_volume(cells, pos) : baseline::lateral_volume(cells, pos);
  for (unsigned int ring = 0; ring < 2; ++ring) {
    const unsigned int j = ring == 0 ? 0 : n_along;
    const double sign = ring == 0 ? -1.0 : 1.0;
    Vec3 c{0, 0, 0};
    for (unsigned int i = 0; i < n_around; ++i)
      for (int d = 0; d < 3; ++d)
        c[d] += pos[node(i, j)][d] / n_around;
    for (unsigned int i = 0; i < n_around; ++i)
      vol += sign * dot(c, cross(pos[node(i, j)], pos[node(i + 1, j)])) / 6.0;
  }
  return vol;
}

} // namespace cemdem::membrane
