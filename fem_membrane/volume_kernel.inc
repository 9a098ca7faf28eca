// The lateral surface's part of the enclosed volume (pressure.cc), included
// there once per instruction set like the force kernels (membrane_force.cc):
// with AVX2 a cell's four points are one register instead of two, and the
// bits are the same. The points of a cell side by side (gauss_points.h),
// summed in (cell, point) order.

double lateral_volume(const std::vector<std::array<unsigned int, 4>>& cells,
                      const std::vector<Vec3>& pos) {
  using namespace lanes;
  const v4 xi = gauss_xi(), eta = gauss_eta(), one = splat4(1.0);
  const v4 n0 = (one - xi) * (one - eta), n1 = xi * (one - eta), n2 = (one - xi) * eta,
           n3 = xi * eta;
  double vol = 0;
  for (const auto& cell : cells) {
    const Vec3 &x0 = pos[cell[0]], &x1 = pos[cell[1]], &x2 = pos[cell[2]], &x3 = pos[cell[3]];
    v4 xq[3], tx[3], te[3];
    for (int d = 0; d < 3; ++d) {
      xq[d] = n0 * splat4(x0[d]) + n1 * splat4(x1[d]) + n2 * splat4(x2[d]) + n3 * splat4(x3[d]);
      tx[d] = (one - eta) * splat4(x1[d] - x0[d]) + eta * splat4(x3[d] - x2[d]);
      te[d] = (one - xi) * splat4(x2[d] - x0[d]) + xi * splat4(x3[d] - x1[d]);
    }
    const v4 c0 = tx[1] * te[2] - tx[2] * te[1], c1 = tx[2] * te[0] - tx[0] * te[2],
             c2 = tx[0] * te[1] - tx[1] * te[0];
    vol = sum_in_order(splat4(0.25) * (xq[0] * c0 + xq[1] * c1 + xq[2] * c2) / splat4(3.0), vol);
  }
  return vol;
}
