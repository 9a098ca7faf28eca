#pragma once
// Fabric tensors of the contact network (paper Eqs. 1-2, after Woodcock):
//   R_ij   = (1/N) sum_c n_i n_j            contact orientation
//   F^n_ij = (1/N) sum_c f_n n_i n_j        normal force
//   F^s_ij = (1/N) sum_c |f_s| n_i n_j      shear force (magnitude, binned by the normal,
//                                           as the paper's shear-force histograms)
// with their eigen-decomposition. z is the loading axis: each eigenvalue is
// attributed to the coordinate axis its eigenvector is closest to, which gives
// the paper's descriptors lambda_y/lambda_x, lambda_z/lambda_x, lambda_z/lambda_y
// (Table 4, Fig. 19).

#include "dem/vec3.h"

#include <array>
#include <span>

namespace cemdem::analysis {

struct Fabric {
  Tensor3 tensor{};                   // as defined above (F^n, F^s in N)
  std::array<double, 3> eigenvalue{}; // ascending
  std::array<Vec3, 3> eigenvector{};  // unit, eigenvector[k] for eigenvalue[k]
  // Eigenvalues attributed to the x, y, z axes (see above).
  double lambda_x = 0, lambda_y = 0, lambda_z = 0;
  // Deviatoric anisotropy sqrt(3/2 d:d) of d = T/tr(T) - I/3: 0 when isotropic,
  // (lambda_z - lambda_x)/tr(T) when axisymmetric about z, 1 when every contact
  // is along one axis [-].
  double anisotropy = 0;
  std::size_t contacts = 0;

  double y_over_x() const { return lambda_y / lambda_x; }
  double z_over_x() const { return lambda_z / lambda_x; }
  double z_over_y() const { return lambda_z / lambda_y; }
  double trace() const { return tensor[0][0] + tensor[1][1] + tensor[2][2]; }
};

// (1/N) sum_c w_c n_c n_c^T for unit normals n and weights w (empty: all 1),
// decomposed. No contacts: the zero tensor, zero eigenvalues.
Fabric fabric(std::span<const Vec3> normals, std::span<const double> weights = {});

// Eigen-decomposition of a symmetric tensor (ascending eigenvalues).
void decompose(Fabric& f);

} // namespace cemdem::analysis
