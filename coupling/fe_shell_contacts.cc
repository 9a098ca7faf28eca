// FeShell::find_contacts: the grains' contacts with the sleeve's facets, and
// how touches of one grain on neighbouring facets become one contact.
//
// A grain near a crease of the sleeve touches two or more facets whose
// normals differ by less than the merge angle: one contact seen from each.
// Keeping only the deepest made the contact's normal jump by the crease's
// angle whenever two touches were equally deep, and a grain pressed into a
// fold chattered between them, its force turning by that angle every step
// (at 400 kPa on the quick FE specimen, 37 degrees, the net force of most
// grains on the sleeve a tenth of a contact force: the unbalanced force ratio
// stalled at 0.02-0.025 against the tolerance 0.01). The touches of a group
// are therefore blended: the deepest overlap, the normal and contact point
// weighted by how close each touch is to the deepest (zero at 0.9 of its
// overlap, so that two touches swapping places move the contact
// continuously), and the reaction shared among the facets by the same
// weights. The blend is not the gradient of a potential, so it is kept to
// near-ties: blending from half the deepest overlap converged as well but
// let an undamped grain bouncing in the sleeve gain 5 % of its energy
// (test_fe_shell.cc), 0.9 keeps it within the test's 1e-3. Between the merge angle and the
// separation angle a touch is partly its own contact (its overlap scaled
// down) and partly in the group, so that a contact also appears continuously
// as the sleeve folds round the grain.

#include "coupling/fe_shell.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cemdem {

namespace {

// Touches of one grain whose normals are closer than the merge angle (45
// degrees: more than the crease between neighbouring cells of a sleeve meshed
// at the grain size) are one contact; beyond the separation angle (60
// degrees: the sleeve wrapped round the grain) each is a contact of its own.
const double cos_merge = std::cos(std::numbers::pi / 4);
const double cos_separate = std::cos(std::numbers::pi / 3);

// How much of a touch whose normal makes cosine c with a group's lead
// belongs to that group [-]: 1 within the merge angle, 0 beyond the
// separation angle, linear in the cosine between.
double merge_fraction(double c) {
  return std::clamp((c - cos_separate) / (cos_merge - cos_separate), 0.0, 1.0);
}

} // namespace

void FeShell::find_contacts(const Particles& p, const MaterialTable& materials, std::size_t lo,
                            std::size_t hi, ChunkContacts& out) const {
  const auto& v = membrane_->velocities();
  const std::vector<std::uint32_t>& near = neighbours_.near();
  std::vector<Touch>& touches = out.touches;
  out.requests.clear();
  out.scatter.clear();
  for (std::size_t i = lo; i < hi; ++i) {
    // The grains near the sleeve are a sparse subset of the particle arrays:
    // ask for their data a few grains ahead (BoundaryContacts::apply_all).
    if (i + 8 < hi) {
      const std::size_t k8 = near[i + 8];
      __builtin_prefetch(&p.x[k8]);
      __builtin_prefetch(&p.radius[k8]);
      __builtin_prefetch(&p.id[k8]);
      __builtin_prefetch(&p.material[k8]);
      neighbours_.prefetch(k8);
    }
    const std::size_t k = near[i];
    find_touches(p.x[k], p.radius[k], neighbours_.of(k), touches);
    if (touches.empty())
      continue;
    // Deepest first.
    std::sort(touches.begin(), touches.end(), [](const Touch& a, const Touch& b) {
      return a.overlap != b.overlap ? a.overlap > b.overlap : a.facet < b.facet;
    });
    group_touches(touches, out.groups);
    const PairMaterial& pm = materials.pair(material_, p.material[k]);
    for (std::size_t g = 0; g < out.groups.size(); ++g) {
      const Group& grp = out.groups[g];
      Scatter sc;
      sc.parts = grp.parts;
      Vec3 n, point, vs;
      double total = 0;
      for (int a = 0; a < grp.parts; ++a)
        total += grp.weight[a];
      for (int a = 0; a < grp.parts; ++a) {
        const Touch& t = touches[grp.member[a]];
        const double share = grp.weight[a] / total;
        const auto& nd = facets_[t.facet].node;
        Vec3 vt;
        for (int b = 0; b < 3; ++b)
          vt += t.cp.w[b] * to_vec3(v[nd[b]]);
        n += share * t.n;
        point += share * t.cp.point;
        vs += share * vt;
        sc.facet[a] = t.facet;
        sc.w[a] = t.cp.w;
        sc.share[a] = share;
      }
      n = n / norm(n);
      const double overlap = grp.scale * touches[grp.member[0]].overlap;
      sc.kn = contacts_.law().normal_stiffness(pm, p.radius[k], overlap);
      sc.point = point;
      // History by grain and by depth rank among its contacts with the sleeve.
      const std::uint64_t key = p.id[k] * max_contacts_per_grain + g;
      out.requests.push_back(
          {static_cast<std::uint32_t>(k), &pm, n, overlap, point - p.x[k], vs, key});
      out.scatter.push_back(sc);
    }
  }
}

void FeShell::find_touches(const Vec3& xk, double r,
                           std::pair<const std::uint32_t*, const std::uint32_t*> candidates,
                           std::vector<Touch>& touches) const {
  const auto& x = membrane_->positions();
  const auto& v = membrane_->velocities();
  const double r2 = r * r;
  touches.clear();
  for (const std::uint32_t* f = candidates.first; f != candidates.second; ++f) {
    // The plane distance never exceeds the closest-point distance. The
    // margin keeps round-off from dropping a contact the search would keep:
    // it is 1e-9 r^2, the round-off of dot(x, n) - offset about 1e-16 |x| r.
    // A collapsed facet is infinitely far; its neighbours carry the contact.
    const Plane& plane = planes_[*f];
    const double h = dot(xk, plane.inward) - plane.offset;
    if (h * h > r2 * (1 + 1e-9))
      continue;
    const Vec3& inward = plane.inward;
    const auto& nd = facets_[*f].node;
    // The nodes' velocities, wanted if the facet touches: fetched while
    // the closest point is found.
    for (const std::uint32_t node : nd)
      __builtin_prefetch(&v[node]);
    const Vec3 a = to_vec3(x[nd[0]]), b = to_vec3(x[nd[1]]), c = to_vec3(x[nd[2]]);
    const ClosestPoint cp = closest_point_on_triangle(xk, a, b, c);
    if (!(cp.distance2 < r2))
      continue;
    const Vec3 d = xk - cp.point;
    const double dist = std::sqrt(cp.distance2);
    // A centre behind the facet's plane means penetration only where the
    // closest point lies inside the facet. At an edge or a vertex it is the
    // rim of a pocket: a grain that bulges the sleeve outward sits beyond
    // the planes of the flat facets around the pocket and touches their
    // edges from the pocket's side, a contact along d like any other.
    // Taken as penetration, it claimed an overlap r + dist and threw the
    // rim's nodes off (the quick cemented FE case at 6.5 % axial strain).
    const bool on_face = cp.w[0] > 0 && cp.w[1] > 0 && cp.w[2] > 0;
    if (dot(d, inward) >= 0 || (!on_face && dist > 0))
      touches.push_back({cp, *f, dist > 0 ? d / dist : inward, r - dist});
    else
      touches.push_back({cp, *f, inward, r + dist});
  }
}

void FeShell::group_touches(const std::vector<Touch>& touches, std::vector<Group>& groups) {
  // Touches deepest first: each joins the group of the lead it is closest to
  // in direction, by its merge fraction, and what is left of it leads a group
  // of its own with its overlap scaled down by that much.
  groups.clear();
  for (std::size_t t = 0; t < touches.size(); ++t) {
    int best = -1;
    double m_best = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const double m = merge_fraction(dot(touches[t].n, touches[groups[g].member[0]].n));
      if (m > m_best) {
        m_best = m;
        best = static_cast<int>(g);
      }
    }
    if (best >= 0) {
      Group& g = groups[static_cast<std::size_t>(best)];
      const double lead = touches[g.member[0]].overlap;
      const double w = m_best * (touches[t].overlap - 0.9 * lead);
      if (w > 0 && g.parts < max_parts) {
        g.member[g.parts] = static_cast<std::uint32_t>(t);
        g.weight[g.parts] = w;
        ++g.parts;
      }
    }
    if (m_best < 1 && groups.size() < max_contacts_per_grain) {
      Group g;
      g.member[0] = static_cast<std::uint32_t>(t);
      g.weight[0] = 0.1 * touches[t].overlap;
      g.parts = 1;
      g.scale = 1 - m_best;
      groups.push_back(g);
    }
  }
}

} // namespace cemdem
