// Hertz–Mindlin's BoundaryLaw::forces on W = lanes contacts at a time,
// included by hertz_mindlin_law.cc after hertz_mindlin_kernel.inc (whose lanes
// it uses), once per instruction set. The kinematics are those of
// boundary_kinematics(), term by term; the law is lane_force().

void boundary_run(const BoundaryLaneArgs& A) {
  constexpr int W = lanes;
  const Particles& p = *A.particles;
  const BoundaryContacts::Request* __restrict req = A.requests;
  const ShearHistory none{};
  const vd vdt = splat(A.dt);
  // The constants once per material of the batch (a boundary has one or a few).
  std::vector<hertz::Constants> constants;
  constants.reserve(A.n_materials);
  for (std::size_t t = 0; t < A.n_materials; ++t)
    constants.emplace_back(*A.materials[t]);
  for (std::size_t k = A.lo; k < A.hi; k += W) {
    const int valid = static_cast<int>(std::min<std::size_t>(W, A.hi - k));
    // Lanes past the end repeat the last contact; they are not stored.
    std::size_t q[W];
    std::uint32_t i[W];
    const ShearHistory* h[W];
    const hertz::Constants* c[W];
    for (int l = 0; l < W; ++l) {
      q[l] = k + static_cast<std::size_t>(std::min(l, valid - 1));
      i[l] = req[q[l]].particle;
      h[l] = A.history[q[l]] ? A.history[q[l]] : &none;
      c[l] = &constants[A.material_index[q[l]]];
    }
    const V3 n = gather3([&](int l) -> const Vec3& { return req[q[l]].n; });
    const vd overlap = gather([&](int l) { return req[q[l]].overlap; });
    const V3 branch = gather3([&](int l) -> const Vec3& { return req[q[l]].branch; });
    const V3 vs = gather3([&](int l) -> const Vec3& { return req[q[l]].v_surface; });
    const vd r = gather([&](int l) { return p.radius[i[l]]; });
    const vd m = gather([&](int l) { return p.mass[i[l]]; });
    const V3 v = gather3([&](int l) -> const Vec3& { return p.v[i[l]]; });
    const V3 w = gather3([&](int l) -> const Vec3& { return p.w[i[l]]; });
    const V3 fs_old = gather3([&](int l) -> const Vec3& { return h[l]->fs; });
    const V3 n_old = gather3([&](int l) -> const Vec3& { return h[l]->n; });
    const vd ks_old = gather([&](int l) { return h[l]->ks; });
    const vd fn_coef = gather([&](int l) { return c[l]->fn_coef; });
    const vd ks_coef = gather([&](int l) { return c[l]->ks_coef; });
    const vd cn_coef = gather([&](int l) { return c[l]->cn_coef; });
    const vd cs_coef = gather([&](int l) { return c[l]->cs_coef; });
    const vd friction = gather([&](int l) { return c[l]->friction; });
    // The boundary is flat and infinitely massive on the grain scale.
    const V3 v_rel = (v + cross(w, branch)) - vs;
    const vd twist = splat(0.5) * dot(w, n) * vdt;
    const LaneResult law = lane_force({n, overlap, r, m, v_rel, twist, fs_old, n_old, ks_old,
                                       fn_coef, ks_coef, cn_coef, cs_coef, friction},
                                      vdt, valid);
    for (int l = 0; l < valid; ++l)
      A.out[q[l]] = {lane(law.force, l),
                     {lane(law.fs, l), lane(n, l), law.ks[l]},
                     law.damping[l],
                     law.friction_loss[l]};
  }
}
