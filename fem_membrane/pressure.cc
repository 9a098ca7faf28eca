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
#include "internal.h"

namespace cemdem::membrane {

namespace {
constexpr double gp_lo = 0.5 - 0.28867513459481288225;
constexpr double gp_hi = 0.5 + 0.28867513459481288225;
constexpr double gauss[4][2] = {{gp_lo, gp_lo}, {gp_hi, gp_lo}, {gp_lo, gp_hi}, {gp_hi, gp_hi}};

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

double Membrane::Impl::volume(const std::vector<Vec3>& pos) const {
  double vol = 0;
  for (const auto& cell : cells) {
    const Vec3 &x0 = pos[cell[0]], &x1 = pos[cell[1]], &x2 = pos[cell[2]], &x3 = pos[cell[3]];
    for (const auto& gq : gauss) {
      const double xi = gq[0], eta = gq[1];
      Vec3 xq, tx, te;
      for (int d = 0; d < 3; ++d) {
        xq[d] = (1 - xi) * (1 - eta) * x0[d] + xi * (1 - eta) * x1[d] + (1 - xi) * eta * x2[d] +
                xi * eta * x3[d];
        tx[d] = (1 - eta) * (x1[d] - x0[d]) + eta * (x3[d] - x2[d]);
        te[d] = (1 - xi) * (x2[d] - x0[d]) + xi * (x3[d] - x1[d]);
      }
      vol += 0.25 * dot(xq, cross(tx, te)) / 3.0;
    }
  }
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
