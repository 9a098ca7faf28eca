#include "triaxial/swave_probe.h"

#include "base/error.h"
#include "dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace cemdem {

ProbeGeometry select_probe_geometry(const Particles& p, double z_bottom, double z_top,
                                    double zone_diameter, double zone_thickness, int receivers,
                                    int per_receiver, std::span<const int> load_paths) {
  ProbeGeometry g;
  const double rz = 0.5 * zone_diameter;
  const double z_source = z_top - zone_thickness;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double r = std::hypot(p.x[k].x, p.x[k].y);
    if (r <= rz && p.x[k].z >= z_source)
      g.source.push_back(p.id[k]);
  }
  if (g.source.empty())
    throw Error("shear-wave probe: no particle in the transmitting zone (diameter " +
                std::to_string(zone_diameter) + " m, thickness " + std::to_string(zone_thickness) +
                " m)");
  std::sort(g.source.begin(), g.source.end());
  std::vector<GlobalId> taken;
  for (int k = 1; k <= receivers; ++k) {
    const double z = z_source - k * (z_source - z_bottom) / (receivers + 1);
    // The per_receiver nearest particles; ties broken by global id, so the
    // choice does not depend on the local order.
    std::vector<std::pair<double, GlobalId>> d;
    d.reserve(p.size());
    std::unordered_map<GlobalId, std::size_t> at;
    for (std::size_t q = 0; q < p.size(); ++q) {
      d.emplace_back(norm2(p.x[q] - Vec3{0, 0, z}), p.id[q]);
      at[p.id[q]] = q;
    }
    const auto m = static_cast<std::size_t>(std::max(1, per_receiver));
    // Nearest first; a particle of the source or of an earlier receiver is
    // passed over (on a short specimen the receivers' neighborhoods meet).
    std::sort(d.begin(), d.end());
    std::vector<GlobalId> ids;
    double zm = 0, rmax = 0;
    for (std::size_t q = 0; q < d.size() && ids.size() < m; ++q) {
      const GlobalId id = d[q].second;
      if (std::find(taken.begin(), taken.end(), id) != taken.end() ||
          std::binary_search(g.source.begin(), g.source.end(), id) ||
          (!load_paths.empty() && load_paths[at[id]] < 3))
        continue;
      taken.push_back(id);
      ids.push_back(id);
      const Vec3& x = p.x[at[id]];
      zm += x.z;
      rmax = std::max(rmax, std::hypot(x.x, x.y));
    }
    if (ids.size() < m)
      throw Error("shear-wave probe: too few particles for receiver " + std::to_string(k));
    zm /= static_cast<double>(m);
    if (!g.receiver_z.empty() && !(zm < g.receiver_z.back()))
      throw Error("shear-wave probe: receiver " + std::to_string(k) +
                  " is not below the one above it: use fewer receivers or fewer particles "
                  "per receiver");
    g.receivers.push_back(ids);
    g.receiver_z.push_back(zm);
    g.receiver_r.push_back(rmax);
  }
  return g;
}

void ProbeTraces::subtract(const ProbeTraces& ambient) {
  if (ambient.size() != size() || ambient.ux.size() != ux.size())
    throw Error("shear-wave probe: ambient record does not match the probe");
  for (std::size_t k = 0; k < size(); ++k) {
    source_ux[k] -= ambient.source_ux[k];
    source_vx[k] -= ambient.source_vx[k];
  }
  for (std::size_t r = 0; r < ux.size(); ++r)
    for (std::size_t k = 0; k < size(); ++k) {
      ux[r][k] -= ambient.ux[r][k];
      vx[r][k] -= ambient.vx[r][k];
    }
}

double Pulse::velocity(double t) const {
  if (amplitude == 0 || t < 0 || t * frequency > 1.0)
    return 0.0;
  return amplitude * std::sin(2.0 * std::numbers::pi * frequency * t);
}

void share_geometry(ProbeSystem& sys, ProbeGeometry& g) {
  std::vector<GlobalId> ids{g.source.size()};
  ids.insert(ids.end(), g.source.begin(), g.source.end());
  ids.push_back(g.receivers.size());
  for (const auto& r : g.receivers) {
    ids.push_back(r.size());
    ids.insert(ids.end(), r.begin(), r.end());
  }
  std::vector<double> at = g.receiver_z;
  at.insert(at.end(), g.receiver_r.begin(), g.receiver_r.end());
  sys.share(ids);
  sys.share(at);
  std::size_t k = 0;
  auto take = [&](std::vector<GlobalId>& to) {
    const auto n = static_cast<std::size_t>(ids.at(k++));
    to.assign(ids.begin() + static_cast<std::ptrdiff_t>(k),
              ids.begin() + static_cast<std::ptrdiff_t>(k + n));
    k += n;
  };
  take(g.source);
  g.receivers.resize(static_cast<std::size_t>(ids.at(k++)));
  for (auto& r : g.receivers)
    take(r);
  const std::size_t n = g.receivers.size();
  g.receiver_z.assign(at.begin(), at.begin() + static_cast<std::ptrdiff_t>(n));
  g.receiver_r.assign(at.begin() + static_cast<std::ptrdiff_t>(n), at.end());
}

ProbeTraces run_probe(ProbeSystem& sys, const ProbeGeometry& g, const Pulse& pulse,
                      double record_time, const std::function<void()>& step,
                      const std::function<void(double)>& at_step) {
  Simulation& sim = sys.sim();
  Particles& p = sim.particles;
  // The source's grains, then the receivers' (rec_of: the receiver of each).
  const std::size_t ns = g.source.size();
  std::vector<GlobalId> ids = g.source;
  std::vector<std::size_t> rec_of;
  for (std::size_t r = 0; r < g.receivers.size(); ++r)
    for (GlobalId id : g.receivers[r]) {
      ids.push_back(id);
      rec_of.push_back(r);
    }
  LocalGrains grains(sim, std::move(ids));
  const std::vector<GrainSample> start = sys.sample(grains);

  ProbeTraces tr;
  tr.ux.resize(g.receivers.size());
  tr.vx.resize(g.receivers.size());
  auto sample = [&](double t) {
    const std::vector<GrainSample> now = sys.sample(grains);
    tr.t.push_back(t);
    double ux = 0, vx = 0;
    for (std::size_t q = 0; q < ns; ++q) {
      ux += now[q].x.x - start[q].x.x;
      vx += now[q].v.x;
    }
    const double n = static_cast<double>(ns);
    tr.source_ux.push_back(ux / n);
    tr.source_vx.push_back(vx / n);
    const std::size_t nr = g.receivers.size();
    std::vector<double> u(nr, 0.0), w(nr, 0.0);
    for (std::size_t q = ns; q < now.size(); ++q) {
      u[rec_of[q - ns]] += now[q].x.x - start[q].x.x;
      w[rec_of[q - ns]] += now[q].v.x;
    }
    for (std::size_t r = 0; r < nr; ++r) {
      const double m = static_cast<double>(g.receivers[r].size());
      tr.ux[r].push_back(u[r] / m);
      tr.vx[r].push_back(w[r] / m);
    }
  };
  // Every copy of a source grain this process holds, ghosts too: what reads
  // a ghost before its next refresh sees the motion its owner is given.
  auto drive = [&](const auto& set) {
    grains.update();
    for (std::size_t q = 0; q < ns; ++q)
      for (std::size_t k : grains.copies(q))
        set(k, q);
  };

  const double dt = sim.time_step();
  const double pulse_end = 1.0 / pulse.frequency;
  const auto steps = static_cast<std::size_t>(std::ceil(record_time / dt - 1e-9));
  sample(0.0);
  bool driving = true;
  for (std::size_t s = 0; s < steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    if (driving) {
      // The drift of this step moves the zone by v(t + dt/2) dt.
      const double v = pulse.velocity(t + 0.5 * dt);
      drive([&](std::size_t k, std::size_t) {
        p.fixed[k] = 1;
        p.v[k] = {v, 0, 0};
        p.w[k] = {};
      });
    }
    step();
    const double t1 = static_cast<double>(s + 1) * dt;
    if (driving && t1 >= pulse_end) {
      drive([&](std::size_t k, std::size_t q) {
        p.fixed[k] = start[q].fixed;
        p.v[k] = {};
      });
      driving = false;
    }
    sample(t1);
    if (at_step)
      at_step(t1);
  }
  return tr;
}

ProbeTraces run_probe(Simulation& sim, const ProbeGeometry& g, const Pulse& pulse,
                      double record_time, const std::function<void()>& step,
                      const std::function<void(double)>& at_step) {
  SerialProbeSystem sys(sim);
  return run_probe(sys, g, pulse, record_time, step, at_step);
}

ProbeAnalysis analyze_probe(const ProbeTraces& tr, const ProbeGeometry& g, const PickOptions& pick,
                            double window) {
  ProbeAnalysis a;
  const std::size_t n = tr.ux.size();
  std::vector<double> lobe;
  for (std::size_t r = 0; r < n; ++r) {
    a.arrival.push_back(first_arrival(tr.t, tr.ux[r], pick));
    lobe.push_back(first_lobe_time(tr.t, tr.ux[r], pick));
  }
  const double dt = tr.size() > 1 ? tr.t[1] - tr.t[0] : 0.0;
  for (std::size_t r = 0; r + 1 < n; ++r) {
    a.distance.push_back(std::abs(g.receiver_z[r] - g.receiver_z[r + 1]));
    const bool picked = a.arrival[r] >= 0 && a.arrival[r + 1] >= 0;
    a.delay_sts.push_back(picked ? a.arrival[r + 1] - a.arrival[r] : -1.0);
    double cc = -1;
    if (picked && dt > 0) {
      std::vector<double> sa = tr.ux[r], sb = tr.ux[r + 1];
      if (window > 0) {
        sa = windowed(tr.t, tr.ux[r], lobe[r] - window, lobe[r] + window);
        sb = windowed(tr.t, tr.ux[r + 1], lobe[r + 1] - window, lobe[r + 1] + window);
      }
      const double max_lag = tr.t.back() - tr.t.front();
      cc = cross_correlation_delay(sa, sb, dt, max_lag);
    }
    a.delay_cc.push_back(cc);
  }
  a.vs_sts = pair_velocities(a.distance, a.delay_sts);
  a.vs_cc = pair_velocities(a.distance, a.delay_cc);
  std::vector<double> x(n, 0.0), t_cc(n, 0.0);
  for (std::size_t r = 1; r < n; ++r) {
    x[r] = x[r - 1] + a.distance[r - 1];
    t_cc[r] = t_cc[r - 1] >= 0 && a.delay_cc[r - 1] >= 0 ? t_cc[r - 1] + a.delay_cc[r - 1] : -1.0;
  }
  const VelocityFit sts = least_squares_velocity_fit(x, a.arrival);
  const VelocityFit cc = least_squares_velocity_fit(x, t_cc);
  a.vs_sts_ls = sts.velocity;
  a.vs_cc_ls = cc.velocity;
  a.vs_sts_std = sts.std;
  a.vs_cc_std = cc.std;
  a.vs = a.vs_cc_ls;
  a.picks_disagree = sts.points >= 3 && cc.points >= 3 &&
                     (!(sts.velocity > 0 && cc.velocity > 0) ||
                      std::abs(sts.velocity - cc.velocity) > std::hypot(sts.std, cc.std));
  double src_peak = 0, last_peak = 0;
  for (double u : tr.source_ux)
    src_peak = std::max(src_peak, std::abs(u));
  if (n > 0)
    for (double u : tr.ux[n - 1])
      last_peak = std::max(last_peak, std::abs(u));
  a.response = src_peak > 0 ? last_peak / src_peak : 0.0;
  return a;
}

} // namespace cemdem
