// Construction, state access, loads and constraints of the membrane.
#include "dealii_side.h"
#include "material.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cemdem::membrane {

Membrane::Impl::Impl() = default;
Membrane::Impl::~Impl() = default;

Membrane::Membrane(const MembraneParameters& parameters) : impl(std::make_unique<Impl>()) {
  parameters.validate();
  Impl& m = *impl;
  m.prm = parameters;
  m.n_around = parameters.cells_around;
  m.n_along = parameters.cells_along;
  if (parameters.element_size > 0) {
    m.n_around = 4 * static_cast<unsigned int>(
                         std::ceil(2 * M_PI * parameters.radius / parameters.element_size / 4));
    m.n_along = static_cast<unsigned int>(std::ceil(parameters.height / parameters.element_size));
    m.prm.cells_around = m.n_around;
    m.prm.cells_along = m.n_along;
  }
  const double E = parameters.youngs_modulus, nu = parameters.poisson_ratio;
  m.mu = E / (2 * (1 + nu));
  m.lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  m.E_plane = E / (1 - nu * nu);
  m.D = E * std::pow(parameters.thickness, 3) / (12 * (1 - nu * nu));
  m.pre2 = parameters.prestretch * parameters.prestretch;
  m.build_mesh();
  m.setup_bending();
  m.x = m.X;
  m.v.assign(m.X.size(), Vec3{0, 0, 0});
  m.v_prev = m.v;
  m.f_ext.assign(m.X.size(), Vec3{0, 0, 0});
  m.contact_pressure.assign(m.cells.size(), 0.0);
  m.bc.fixed.assign(3 * m.X.size(), 0);
  m.pressure = [](double) { return 0.0; };
}

Membrane::~Membrane() = default;

const MembraneParameters& Membrane::parameters() const {
  return impl->prm;
}

void Membrane::set_kernel_isa(CellKernelIsa isa) {
  if (!cell_kernel_isa_supported(isa))
    throw std::invalid_argument("this CPU has no AVX2 for the membrane's cell kernel");
  impl->isa = isa;
}
unsigned int Membrane::n_nodes() const {
  return impl->n_nodes();
}
unsigned int Membrane::n_cells() const {
  return static_cast<unsigned int>(impl->cells.size());
}
unsigned int Membrane::cells_around() const {
  return impl->n_around;
}
unsigned int Membrane::cells_along() const {
  return impl->n_along;
}
unsigned int Membrane::node(unsigned int i, unsigned int j) const {
  return impl->node(i, j);
}

std::vector<unsigned int> Membrane::ring_nodes(EndRing ring) const {
  std::vector<unsigned int> r;
  const unsigned int j = ring == EndRing::bottom ? 0 : impl->n_along;
  for (unsigned int i = 0; i < impl->n_around; ++i)
    r.push_back(impl->node(i, j));
  return r;
}

std::array<unsigned int, 4> Membrane::cell_nodes(unsigned int cell) const {
  return impl->cells.at(cell);
}

const std::vector<Vec3>& Membrane::reference_positions() const {
  return impl->X;
}
const std::vector<Vec3>& Membrane::positions() const {
  return impl->x;
}
const std::vector<Vec3>& Membrane::velocities() const {
  return impl->v;
}
const std::vector<double>& Membrane::nodal_masses() const {
  return impl->mass;
}

void Membrane::set_positions(const std::vector<Vec3>& x) {
  if (x.size() != impl->X.size())
    throw std::invalid_argument("Membrane::set_positions: wrong number of nodes");
  impl->x = x;
  impl->state_valid = false;
}
void Membrane::set_velocities(const std::vector<Vec3>& v) {
  if (v.size() != impl->X.size())
    throw std::invalid_argument("Membrane::set_velocities: wrong number of nodes");
  impl->v = v;
  impl->v_prev = v;
  impl->started = false;
}
double Membrane::time() const {
  return impl->t;
}
void Membrane::set_time(double t) {
  impl->t = t;
}

void Membrane::set_pressure(std::function<double(double)> pressure, bool on_end_caps) {
  impl->pressure = std::move(pressure);
  impl->pressure_on_caps = on_end_caps;
}
void Membrane::set_pressure(double pressure, bool on_end_caps) {
  set_pressure([pressure](double) { return pressure; }, on_end_caps);
}
double Membrane::pressure() const {
  return impl->pressure(impl->t);
}

void Membrane::prescribe_end_ring(EndRing ring, std::function<Vec3(double)> displacement,
                                  std::array<bool, 3> mask) {
  const int r = ring == EndRing::bottom ? 0 : 1;
  impl->bc.displacement[r] = std::move(displacement);
  impl->bc.mask[r] = mask;
}

void Membrane::fix_node_component(unsigned int node, unsigned int component) {
  if (node >= impl->n_nodes() || component > 2)
    throw std::invalid_argument("Membrane::fix_node_component: node or component out of range");
  impl->bc.fixed[3 * node + component] = 1;
}

void Membrane::fix_in_plane_rigid_modes() {
  const unsigned int q = impl->n_around / 4;
  fix_node_component(impl->node(0, 0), 1);     // at +x: hoop = y
  fix_node_component(impl->node(2 * q, 0), 1); // at -x
  fix_node_component(impl->node(q, 0), 0);     // at +y: hoop = x
  fix_node_component(impl->node(3 * q, 0), 0); // at -y
}

void Membrane::add_nodal_force(unsigned int node, const Vec3& force) {
  for (int d = 0; d < 3; ++d)
    impl->f_ext.at(node)[d] += force[d];
}
void Membrane::clear_nodal_forces() {
  impl->f_ext.assign(impl->X.size(), Vec3{0, 0, 0});
}

void Membrane::set_contact_pressure(const std::vector<double>& per_cell) {
  if (per_cell.size() != impl->cells.size())
    throw std::invalid_argument("Membrane::set_contact_pressure: one value per cell expected");
  impl->contact_pressure = per_cell;
}

std::vector<Vec3> Membrane::internal_forces() const {
  const SolverStateKeeper keep(*impl);
  std::vector<Vec3> f(impl->X.size(), Vec3{0, 0, 0});
  impl->assemble_cell_forces(impl->x, 0.0, false, f);
  if (impl->prm.bending)
    impl->assemble_bending_forces(impl->x, f);
  return f;
}

std::vector<Vec3> Membrane::pressure_forces() const {
  // The cell kernel returns f_int - f_pressure; the difference with f_int
  // alone is the pressure load.
  const SolverStateKeeper keep(*impl);
  const double p = pressure();
  std::vector<Vec3> with(impl->X.size(), Vec3{0, 0, 0}), without = with;
  impl->assemble_cell_forces(impl->x, p, true, with);
  impl->assemble_cell_forces(impl->x, 0.0, false, without);
  if (impl->pressure_on_caps)
    impl->add_cap_pressure(impl->x, p, with);
  std::vector<Vec3> f(impl->X.size());
  for (std::size_t n = 0; n < f.size(); ++n)
    for (int d = 0; d < 3; ++d)
      f[n][d] = without[n][d] - with[n][d];
  return f;
}

double Membrane::enclosed_volume() const {
  return impl->volume(impl->x);
}

Energies Membrane::energies() const {
  const SolverStateKeeper keep(*impl);
  Energies e;
  std::vector<Vec3> f(impl->X.size(), Vec3{0, 0, 0});
  e.membrane = impl->assemble_cell_forces(impl->x, 0.0, false, f);
  e.bending = impl->prm.bending ? impl->assemble_bending_forces(impl->x, f) : 0.0;
  for (std::size_t n = 0; n < f.size(); ++n)
    for (int d = 0; d < 3; ++d)
      e.kinetic += 0.5 * impl->mass[n] * impl->v[n][d] * impl->v[n][d];
  return e;
}

std::vector<PointState> Membrane::point_states() const {
  const Impl& m = *impl;
  std::vector<PointState> states(m.qp.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (unsigned int q = 0; q < 4; ++q) {
      const ReferencePoint& rp = m.qp[4 * c + q];
      PointState& ps = states[4 * c + q];
      double H[3][2] = {{0, 0}, {0, 0}, {0, 0}};
      ps.position = {0, 0, 0};
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d) {
          const unsigned int n = m.cells[c][a];
          const double ua = m.x[n][d] - m.X[n][d];
          H[d][0] += ua * rp.g[a][0];
          H[d][1] += ua * rp.g[a][1];
          ps.position[d] += m.x[n][d] * rp.N[a];
        }
      double F[3][2];
      double Eg[3] = {0, 0, 0};
      for (int d = 0; d < 3; ++d) {
        F[d][0] = rp.E1[d] + H[d][0];
        F[d][1] = rp.E2[d] + H[d][1];
        Eg[0] += rp.E1[d] * H[d][0] + 0.5 * H[d][0] * H[d][0];
        Eg[1] += rp.E2[d] * H[d][1] + 0.5 * H[d][1] * H[d][1];
        Eg[2] += 0.5 * (rp.E1[d] * H[d][1] + rp.E2[d] * H[d][0] + H[d][0] * H[d][1]);
      }
      ps.E = {Eg[0], Eg[1], Eg[2]};
      const double C[3] = {1 + 2 * Eg[0], 1 + 2 * Eg[1], 2 * Eg[2]};
      double En[3] = {m.pre2 * Eg[0] + 0.5 * (m.pre2 - 1), m.pre2 * Eg[1] + 0.5 * (m.pre2 - 1),
                      m.pre2 * Eg[2]};
      double cache[NeoHookeanCache::size];
      for (int f = 0; f < NeoHookeanCache::size; ++f)
        cache[f] = m.c33[cache_index(c, q, f)];
      const LawResult law = m.prm.model == MaterialModel::neo_hookean
                                ? neo_hookean_plane_stress(En, m.mu, m.lambda, cache)
                                : svk_plane_stress(En, m.E_plane, m.prm.poisson_ratio);
      ps.S = {law.S[0], law.S[1], law.S[2]};
      ps.thickness = m.prm.thickness * std::sqrt(law.C33);
      // Cauchy resultant n = t0 F S F^T / j, j = sqrt(det C) the area ratio,
      // in the convected orthonormal basis f1 = F e1/|F e1|, f2 orthogonal.
      const double j = std::sqrt(C[0] * C[1] - C[2] * C[2]);
      double f1[3], f2[3];
      const double l1 = std::sqrt(C[0]);
      for (int d = 0; d < 3; ++d)
        f1[d] = F[d][0] / l1;
      double f2n = 0;
      const double proj = C[2] / l1;
      for (int d = 0; d < 3; ++d) {
        f2[d] = F[d][1] - proj * f1[d];
        f2n += f2[d] * f2[d];
      }
      for (double& comp : f2)
        comp /= std::sqrt(f2n);
      // Components of F^T f_k: (f_k . F_1, f_k . F_2)
      double a1[2] = {0, 0}, a2[2] = {0, 0};
      for (int d = 0; d < 3; ++d) {
        a1[0] += f1[d] * F[d][0];
        a1[1] += f1[d] * F[d][1];
        a2[0] += f2[d] * F[d][0];
        a2[1] += f2[d] * F[d][1];
      }
      auto sform = [&](const double* u, const double* w) {
        return u[0] * (law.S[0] * w[0] + law.S[2] * w[1]) +
               u[1] * (law.S[2] * w[0] + law.S[1] * w[1]);
      };
      const double fac = m.prm.thickness / (j * m.pre2);
      // Prestretch: S acts per natural area; per mesh area it is t0 S, per
      // current area t0 S / j with F including the prestretch factor.
      const double pre = m.pre2;
      ps.N = {fac * pre * sform(a1, a1), fac * pre * sform(a2, a2), fac * pre * sform(a1, a2)};
    }
  return states;
}

std::vector<std::array<double, 3>> Membrane::bending_moments() const {
  const Impl& m = *impl;
  std::vector<std::array<double, 3>> moments(m.X.size(), {0, 0, 0});
  if (!m.prm.bending)
    return moments;
  double f[27];
  for (std::size_t s = 0; s < m.stencils.size(); ++s) {
    double xs[27];
    for (int k = 0; k < 9; ++k)
      for (int d = 0; d < 3; ++d)
        xs[3 * k + d] = m.x[m.stencils[s].nodes[k]][d];
    stencil_kernel(m, m.stencils[s], xs, f, moments[m.stencils[s].nodes[4]].data());
  }
  return moments;
}

namespace {
// The law's cache as the state holds it, point by point (NeoHookeanCache::size
// values each, in cell-major point order), from the cells' blocks of it
// (cache_index), or back: the kernel's layout stays out of the checkpoints.
std::vector<double> reorder_cache(const std::vector<double>& in, bool to_cells) {
  constexpr std::size_t n = NeoHookeanCache::size;
  std::vector<double> out(in.size());
  for (std::size_t c = 0; c < in.size() / (4 * n); ++c)
    for (std::size_t q = 0; q < 4; ++q)
      for (std::size_t f = 0; f < n; ++f) {
        const std::size_t by_cell = cache_index(c, q, f), by_point = n * (4 * c + q) + f;
        if (to_cells)
          out[by_cell] = in[by_point];
        else
          out[by_point] = in[by_cell];
      }
  return out;
}
} // namespace

Membrane::State Membrane::state() const {
  const Impl& m = *impl;
  return {m.x,          m.v,       m.v_prev,     reorder_cache(m.c33, false), m.t, m.state_cmax,
          m.state_smax, m.started, m.state_valid};
}

void Membrane::set_state(const State& s) {
  Impl& m = *impl;
  if (s.x.size() != m.X.size() || s.v.size() != m.X.size() || s.v_prev.size() != m.X.size())
    throw std::invalid_argument("Membrane::set_state: the state is of another mesh (" +
                                std::to_string(s.x.size()) + " nodes, this one has " +
                                std::to_string(m.X.size()) + ")");
  // The law's cache per Gauss point grew with the series updates (material.h):
  // a state written before them has fewer values per point.
  if (s.c33.size() != m.c33.size())
    throw std::invalid_argument(
        "Membrane::set_state: the material cache has " + std::to_string(s.c33.size()) +
        " values, this mesh needs " + std::to_string(m.c33.size()) + " (" +
        std::to_string(NeoHookeanCache::size) +
        " per Gauss point); the state was written by another version of the membrane");
  m.x = s.x;
  m.v = s.v;
  m.v_prev = s.v_prev;
  m.c33 = reorder_cache(s.c33, true);
  m.t = s.time;
  m.state_cmax = s.cmax;
  m.state_smax = s.smax;
  m.started = s.started;
  m.state_valid = s.valid;
}

} // namespace cemdem::membrane
