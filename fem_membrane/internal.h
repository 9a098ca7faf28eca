// Internal data of the membrane: plain arrays only, so that the per-step kernels
// (membrane_force.cc, bending.cc, pressure.cc, explicit.cc) compile without
// deal.II. The deal.II objects (triangulation, DoF handler, Trilinos matrix)
// are behind the forward-declared DealiiSide.
#pragma once

#include "material.h"
#include "membrane.h"

#include <cmath>
#include <functional>
#include <ostream>
#include <string>

namespace cemdem::membrane {

// Writes `path` as what `body` puts into the stream, under a temporary name
// renamed into place (output.cc). A failure (a full disk) throws
// std::system_error with errno, naming the file; the temporary is removed.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);

struct DealiiSide; // mesh.cc / output.cc / implicit.cc

// Reference data of one quadrature point, computed once (mesh.cc).
struct ReferencePoint {
  double g[4][2]; // gradients of the four shape functions in the local basis
  double weight;  // Gauss weight times reference area element, m^2
  double N[4];    // shape function values
  Vec3 E1, E2;    // local orthonormal reference basis (hoop-like, axial-like)
};

// A cell's four ReferencePoints as columns, point q in lane q, for the
// force kernel (membrane_force.cc), which works on the four points at once.
struct alignas(32) CellReference {
  double g[4][2][4]; // g[a][alpha][q]
  double E1[3][4], E2[3][4];
  double weight[4];
};

// The 3x3 node patch of the bending stencil (bending.cc).
struct BendingStencil {
  unsigned int nodes[9]; // (di, dj) in {-1,0,1}^2, index (dj+1)*3 + (di+1)
  double s1, s2;         // reference spacings, m
  // The difference quotients' factors 1/s1^2, 1/s2^2, 1/(4 s1 s2), 1/(2 s1),
  // 1/(2 s2), formed once: the same values the kernel formed every step.
  double i11, i22, i12, h1, h2;
  double area; // tributary reference area, m^2
  double B[3]; // reference curvature b11, b22, b12 (1/m)
};

struct Impl_constraints {
  std::function<Vec3(double)> displacement[2];
  std::array<bool, 3> mask[2] = {{false, false, false}, {false, false, false}};
  std::vector<unsigned char> fixed; // per dof: 1 if fixed at reference value
};

struct Membrane::Impl {
  MembraneParameters prm;
  unsigned int n_around = 0, n_along = 0;

  // Material constants.
  double mu = 0, lambda = 0; // 3D Lame constants, Pa
  double E_plane = 0;        // E/(1-nu^2), Pa
  double D = 0;              // bending stiffness E t^3 / (12 (1-nu^2)), N m
  double pre2 = 1;           // prestretch^2
  CellKernelIsa isa = CellKernelIsa::widest;

  std::vector<Vec3> X, x, v, v_prev;
  std::vector<double> mass;
  std::vector<Vec3> f_ext;
  std::vector<double> contact_pressure;
  std::vector<std::array<unsigned int, 4>> cells; // deal.II lexicographic vertex order
  std::vector<ReferencePoint> qp;                 // 4 per cell
  std::vector<CellReference> cell_ref;            // the same by cell, as columns
  // The neo-Hookean law's cache (material.h), a block per cell, field by
  // field (cache_index below).
  mutable std::vector<double> c33;
  std::vector<BendingStencil> stencils;
  std::vector<unsigned int> stencil_of_node; // index or invalid
  double h_min1 = 0, h_min2 = 0;             // smallest reference spacings
  // Largest principal natural C and S (Pa) at the last force evaluation.
  mutable double state_cmax = 0, state_smax = 0;
  mutable bool state_valid = false;

  std::function<double(double)> pressure;
  bool pressure_on_caps = false;
  Impl_constraints bc;
  double t = 0;
  // Loads of the last static equilibrium; the next solve ramps from them.
  double p_equilibrium = 0;
  std::vector<Vec3> f_equilibrium;
  bool started = false;
  Energies last_energies;

  // Scratch buffers of the gather-scatter force evaluation.
  mutable std::vector<double> cell_force;    // 12 per cell
  mutable std::vector<Vec3> step_residual;   // of the explicit step, kept between steps
  mutable std::vector<double> stencil_force; // 27 per stencil
  mutable std::vector<double> item_energy;   // per cell, stencil or node of a sum

  std::unique_ptr<DealiiSide> dealii_side;
  unsigned int output_counter = 0;
  std::vector<std::pair<double, std::string>> output_records;

  Impl();
  ~Impl();

  unsigned int node(unsigned int i, unsigned int j) const { return j * n_around + (i % n_around); }
  unsigned int n_nodes() const { return static_cast<unsigned int>(X.size()); }

  // mesh.cc
  void build_mesh();
  // membrane_force.cc: adds f_int of the cells (and minus the lateral pressure
  // load if with_pressure) into f; returns the membrane energy.
  double assemble_cell_forces(const std::vector<Vec3>& pos, double p, bool with_pressure,
                              std::vector<Vec3>& f) const;
  // bending.cc: adds the bending internal force into f, returns the energy.
  double assemble_bending_forces(const std::vector<Vec3>& pos, std::vector<Vec3>& f) const;
  void setup_bending();
  // pressure.cc: subtracts the cap pressure load (if on) from f.
  void add_cap_pressure(const std::vector<Vec3>& pos, double p, std::vector<Vec3>& f) const;
  double volume(const std::vector<Vec3>& pos) const;
  // Total residual r = f_int - f_pressure - f_ext * load_factor.
  void residual(const std::vector<Vec3>& pos, double p, double ext_factor, std::vector<Vec3>& r,
                double* energy_membrane = nullptr, double* energy_bending = nullptr) const;
  // explicit.cc
  bool is_constrained(unsigned int n, unsigned int c) const;
  void apply_prescribed(double time, std::vector<Vec3>& pos) const;
};

// For the length of a scope, a force evaluation that only looks: the C33
// start values of the neo-Hookean law and the stiffness bounds of the stable
// step are the solver's state, and an evaluation moves them (to the root at
// the evaluated strain). Output, reports and diagnostics evaluate at other
// moments than the steps do; without this, writing a report changed the
// trajectory in its last bits, and a restarted run, reporting at other steps,
// was no longer the uninterrupted one.
class SolverStateKeeper {
public:
  explicit SolverStateKeeper(const Membrane::Impl& m)
      : m_(m), c33_(m.c33), cmax_(m.state_cmax), smax_(m.state_smax), valid_(m.state_valid) {}
  ~SolverStateKeeper() {
    m_.c33.swap(c33_);
    m_.state_cmax = cmax_;
    m_.state_smax = smax_;
    m_.state_valid = valid_;
  }
  SolverStateKeeper(const SolverStateKeeper&) = delete;
  SolverStateKeeper& operator=(const SolverStateKeeper&) = delete;

private:
  const Membrane::Impl& m_;
  std::vector<double> c33_;
  double cmax_, smax_;
  bool valid_;
};

// Sum in index order: energies summed by OpenMP reductions would depend on
// the number of threads in their last bits.
inline double ordered_sum(const std::vector<double>& a) {
  double s = 0.0;
  for (double x : a)
    s += x;
  return s;
}

// Whether the per-step kernels take their AVX2 build (membrane_force.cc).
bool use_avx2(CellKernelIsa isa);

// Where field f of point q of a cell's law cache sits in Impl::c33: a block of
// NeoHookeanCache::size * 4 values per cell, each field's four points side by
// side (one vector load per field in the kernel).
inline std::size_t cache_index(std::size_t cell, std::size_t q, std::size_t f) {
  return NeoHookeanCache::size * 4 * cell + 4 * f + q;
}

// Element-level kernels shared by the explicit loop and the finite-difference
// tangent of the implicit solver.
// Cell: positions of its 4 nodes (12 doubles) -> f (12 doubles), returns energy.
// If stats is given, it receives the largest principal value over the cell's
// points of the natural C (stats[0]) and of S in Pa (stats[1]), for the
// critical time step of the current state.
double cell_kernel(const Membrane::Impl& m, unsigned int cell, const double* xc, double p,
                   bool with_pressure, double* f, double* stats = nullptr);
// Bending stencil: positions of its 9 nodes (27) -> f (27), returns energy.
double stencil_kernel(const Membrane::Impl& m, const BendingStencil& s, const double* xs, double* f,
                      double* moments = nullptr);

} // namespace cemdem::membrane
