// report.md and report.json of `cemdem compare`.

#include "apps/compare.h"
#include "apps/compare_plots.h"

#include "dem/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace cemdem {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string number(double v, bool integer = false) {
  if (!std::isfinite(v))
    return "—";
  char buf[64];
  if (integer)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.5g", v);
  return buf;
}

std::string relative(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || a == 0)
    return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.3g %%", 100.0 * (b - a) / std::abs(a));
  return buf;
}

double summary_number(const RunData& r, const char* key) {
  const auto& s = r.summary;
  return s.contains(key) && s[key].is_number() ? s[key].get<double>() : nan;
}

struct Row {
  std::string quantity;
  double a, b;
  bool integer = false;
};

std::vector<Row> number_rows(const Comparison& c) {
  const CurveMetrics &a = c.ma, &b = c.mb;
  std::ostringstream residual;
  residual << "residual q: mean over the last " << 100 * c.options.metrics.residual_fraction
           << " % of the axial strain [kPa]";
  std::vector<Row> rows{
      {"E50 [MPa]", a.e50 / 1e6, b.e50 / 1e6},
      {"peak q [kPa]", a.peak_q / 1e3, b.peak_q / 1e3},
      {"axial strain at peak [%]", 100 * a.strain_at_peak, 100 * b.strain_at_peak},
      {"q at the end [kPa]", a.q_end / 1e3, b.q_end / 1e3},
      {residual.str(), a.residual_q / 1e3, b.residual_q / 1e3},
      {"axial strain at the end [%]", 100 * a.strain_end, 100 * b.strain_end},
      {"volumetric strain at the end [%]", 100 * a.volumetric_strain_end,
       100 * b.volumetric_strain_end},
      {"maximum dilation rate -dεv/dεa [-]", a.max_dilation_rate, b.max_dilation_rate},
      {"axial strain at the maximum dilation rate [%]", 100 * a.strain_at_max_dilation,
       100 * b.strain_at_max_dilation},
  };
  if (c.a.cemented || c.b.cemented) {
    const auto bonds = [](const RunData& r, double v) { return r.cemented ? v : nan; };
    rows.push_back(
        {"bonds intact at the end", bonds(c.a, a.bonds_intact), bonds(c.b, b.bonds_intact), true});
    rows.push_back({"bonds broken in tension (normal mode)", bonds(c.a, a.bonds_broken_normal),
                    bonds(c.b, b.bonds_broken_normal), true});
    rows.push_back({"bonds broken in shear", bonds(c.a, a.bonds_broken_shear),
                    bonds(c.b, b.bonds_broken_shear), true});
  }
  rows.push_back(
      {"particles", summary_number(c.a, "particles"), summary_number(c.b, "particles"), true});
  rows.push_back({"steps", summary_number(c.a, "steps"), summary_number(c.b, "steps"), true});
  rows.push_back(
      {"wall time [s]", summary_number(c.a, "wall_time_s"), summary_number(c.b, "wall_time_s")});
  return rows;
}

nlohmann::json metrics_json(const RunData& r, const CurveMetrics& m) {
  nlohmann::json j{{"dir", r.dir.string()},
                   {"label", r.label()},
                   {"E50", m.e50},
                   {"peak_q", m.peak_q},
                   {"axial_strain_at_peak", m.strain_at_peak},
                   {"q_end", m.q_end},
                   {"residual_q", m.residual_q},
                   {"axial_strain_end", m.strain_end},
                   {"volumetric_strain_end", m.volumetric_strain_end},
                   {"max_dilation_rate", m.max_dilation_rate},
                   {"axial_strain_at_max_dilation", m.strain_at_max_dilation}};
  if (r.cemented)
    j["bonds"] = {{"intact", m.bonds_intact},
                  {"broken_normal", m.bonds_broken_normal},
                  {"broken_shear", m.bonds_broken_shear}};
  for (const char* k : {"particles", "steps", "wall_time_s"})
    if (r.summary.contains(k))
      j[k] = r.summary[k];
  return j;
}

std::string percent(double strain) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100 * strain << " %";
  return s.str();
}

void figure(std::ostream& o, const PlotOutcome& plots, const std::string& f,
            const std::string& alt) {
  if (plots.has(f))
    o << "![" << alt << "](" << f << ")\n\n";
}

void write_differing_parameters(std::ostream& o, const Comparison& c) {
  o << "## Parameters that differ\n\n";
  const auto diff = differing_parameters(c.a, c.b);
  if (diff.empty()) {
    o << "None: the two runs read the same parameters.\n\n";
    return;
  }
  o << "| parameter | A | B |\n|---|---|---|\n";
  for (const auto& [name, va, vb] : diff)
    o << "| " << name << " | " << va << " | " << vb << " |\n";
  o << '\n';
}

void write_numbers(std::ostream& o, const Comparison& c) {
  o << "## Numbers\n\nComputed from each run's history.csv with the definitions below "
       "(the same for both runs).\n\n"
    << "| quantity | A | B | B − A | (B − A)/\\|A\\| |\n|---|---|---|---|---|\n";
  for (const Row& r : number_rows(c))
    o << "| " << r.quantity << " | " << number(r.a, r.integer) << " | " << number(r.b, r.integer)
      << " | " << number(r.b - r.a, r.integer) << " | " << relative(r.a, r.b) << " |\n";
}

void write_agreement(std::ostream& o, const CurveAgreement& g) {
  o << "\n## Agreement of the q–εa curves\n\n"
    << "Differences |q_A − q_B| relative to the larger peak (" << number(g.reference_q / 1e3)
    << " kPa), at every history row of either run (the other run interpolated):\n\n"
    << "| range | axial strain | max \\|Δq\\| / peak | mean \\|Δq\\| / peak |\n|---|---|---|---|\n"
    << "| pre-peak (up to the earlier peak) | " << percent(g.start) << " – "
    << percent(g.pre_peak_end) << " | " << number(g.pre_peak_max) << " | "
    << number(g.pre_peak_mean) << " |\n"
    << "| post-peak (to the earlier end) | " << percent(g.pre_peak_end) << " – "
    << percent(g.post_peak_end) << " | " << number(g.post_peak_max) << " | "
    << number(g.post_peak_mean) << " |\n\n"
    << "Largest |εv_A − εv_B| over " << percent(g.start) << " – " << percent(g.post_peak_end)
    << ": " << number(100 * g.volumetric_max) << " %. The numbers are reported, not judged.\n\n";
}

void write_radius_profiles(std::ostream& o, const Comparison& c, const PlotOutcome& plots) {
  o << "## Radius of the lateral boundary along the height\n\n"
    << "At each requested axial strain, the snapshot of each run nearest to it "
       "(`peak`, `end`: the run's own peak and end); radius over the mean radius of the "
       "run's profile at the start of shear.\n\n"
    << "| requested | A: snapshot (axial strain) | B: snapshot (axial strain) |\n|---|---|---|\n";
  bool any_profile = false;
  for (const StrainChoice& k : c.choices) {
    const auto cell = [&](bool has, const RunData::ShearSnapshot& s, const RunData& r) {
      if (!has)
        return std::string("— (no snapshots)");
      any_profile = any_profile || r.profile(s.index);
      return std::to_string(s.index) + " (" + percent(s.axial_strain) + ")" +
             (r.profile(s.index) ? "" : ", no profile");
    };
    o << "| " << k.request << " | " << cell(k.has_a, k.snap_a, c.a) << " | "
      << cell(k.has_b, k.snap_b, c.b) << " |\n";
  }
  o << '\n';
  if (!any_profile)
    o << "Neither run has profiles.csv (written by runs since the boundary's profile was "
         "added to the triaxial output): no profile figure.\n\n";
  figure(o, plots, "radius_profiles.png", "radius profiles");
}

void write_bond_breakage(std::ostream& o, const Comparison& c, const PlotOutcome& plots) {
  o << "## Bond breakage\n\n";
  if (!c.a.cemented && !c.b.cemented) {
    o << "Neither run is cemented: no breakage maps.\n\n";
    return;
  }
  o << "Bonds in the central xz slab |y| ≤ 1.25 D50 (thickness 2.5 D50, D50 the mass-median "
       "grain diameter of the snapshot) through the cell axis, by state, at the snapshots "
       "of the table above; heights above the lowest grain bottom (the bottom platen).\n\n"
    << "| requested | run | snapshot | axial strain | D50 [m] | intact | broken in tension | "
       "broken in shear |\n|---|---|---|---|---|---|---|---|\n";
  for (const StrainChoice& k : c.choices)
    for (const auto& [has, name, snap, s] : {std::tuple{k.slab_a, "A", k.snap_a, &k.bonds_a},
                                             std::tuple{k.slab_b, "B", k.snap_b, &k.bonds_b}})
      if (has) {
        const RunData& r = name == std::string("A") ? c.a : c.b;
        o << "| " << k.request << " | " << name << " | " << snap.index
          << (snap.stage < r.bond_stage ? " (before the bonds were installed)" : "") << " | "
          << percent(snap.axial_strain) << " | " << number(s->d50) << " | " << s->intact.size()
          << " | " << s->normal.size() << " | " << s->shear.size() << " |\n";
      }
  o << '\n';
  for (std::size_t k = 0; k < c.choices.size(); ++k)
    if (has_bond_map(c.choices[k]))
      figure(o, plots, bond_map_file(k), "bond breakage at " + c.choices[k].request);
    else
      o << "No bonds in the slab at `" << c.choices[k].request << "` in either run: no map.\n\n";
}

void write_definitions(std::ostream& o, const MetricOptions& mo) {
  o << "## Definitions\n\n"
    << "- Shear rows: the history.csv rows of the stages of type `shear` (summary.json "
       "`stages`). Strains are zeroed at the start of the first shear, compression positive; "
       "q = σ_axial − σ_radial.\n"
    << "- Peak q: the largest q of the shear rows; its axial strain is that row's.\n"
    << "- E50: (q_peak / 2) / εa at the first crossing of q_peak / 2, linear between rows "
       "(secant modulus); 0 if q starts at or above q_peak / 2.\n"
    << "- q at the end: q of the last shear row. Residual q: ∫ q dεa / (f εa_end) over "
       "[(1 − f) εa_end, εa_end], f = "
    << mo.residual_fraction << ", q linear between rows.\n";
  if (mo.dilation_window > 0)
    o << "- Maximum dilation rate: the largest −dεv/dεa, with dεv/dεa the least-squares slope "
         "of εv against εa over the rows within ±"
      << 100 * mo.dilation_window / 2
      << " % axial strain of each row (rows whose window lies inside the shear); 0 if the "
         "specimen never dilates.\n";
  else
    o << "- Maximum dilation rate: the largest −Δεv/Δεa between consecutive shear rows "
         "(`--dilation-window 0`); 0 if the specimen never dilates.\n";
  o << "- summary.json's peak, E50, end values and maximum dilation rate (window "
    << 100 * MetricOptions{}.dilation_window
    << " %) are computed by the same code (gap/curve_metrics.h) from the same rows.\n";
  o << "- Agreement: |q_A − q_B| at every shear row of either run (the other run linear "
       "between its rows), from the later first shear row to the earlier peak strain "
       "(pre-peak) and from there to the earlier end (post-peak); max and strain-average "
       "(trapezoids), both over the larger peak q.\n"
    << "- Bonds: counts of the last shear row (all bonds of the run, not only the slab).\n"
    << "- Differences: B − A; relative: (B − A) / |A|.\n"
    << "- Particles, steps, wall time: summary.json.\n";
}

void write_markdown(std::ostream& o, const Comparison& c, const PlotOutcome& plots) {
  o << "# Comparison of two triaxial runs\n\n"
    << "- **A**: `" << c.a.dir.string() << "` — " << c.a.label() << "\n"
    << "- **B**: `" << c.b.dir.string() << "` — " << c.b.label() << "\n\n";
  if (!plots.note.empty())
    o << "> Note: " << plots.note << "\n\n";
  write_differing_parameters(o, c);
  write_numbers(o, c);
  write_agreement(o, c.agreement);
  o << "## Curves\n\n";
  figure(o, plots, "q_axial_strain.png", "q against axial strain");
  figure(o, plots, "volumetric_strain_axial_strain.png", "volumetric strain against axial strain");
  figure(o, plots, "bonds_axial_strain.png", "broken bonds against axial strain");
  write_radius_profiles(o, c, plots);
  write_bond_breakage(o, c, plots);
  write_definitions(o, c.options.metrics);
}

} // namespace

fs::path write_comparison(const Comparison& c) {
  const fs::path out = c.options.output;
  fs::create_directories(out);
  const PlotOutcome plots = draw_plots(c, out);
  write_atomically(out / "report.md", [&](std::ostream& o) { write_markdown(o, c, plots); });
  nlohmann::json j{{"a", metrics_json(c.a, c.ma)},
                   {"b", metrics_json(c.b, c.mb)},
                   {"options",
                    {{"residual_fraction", c.options.metrics.residual_fraction},
                     {"dilation_window", c.options.metrics.dilation_window}}},
                   {"agreement",
                    {{"reference_q", c.agreement.reference_q},
                     {"start", c.agreement.start},
                     {"pre_peak_end", c.agreement.pre_peak_end},
                     {"post_peak_end", c.agreement.post_peak_end},
                     {"pre_peak_max", c.agreement.pre_peak_max},
                     {"pre_peak_mean", c.agreement.pre_peak_mean},
                     {"post_peak_max", c.agreement.post_peak_max},
                     {"post_peak_mean", c.agreement.post_peak_mean},
                     {"volumetric_max", c.agreement.volumetric_max}}},
                   {"figures", plots.drawn}};
  write_atomically(out / "report.json", [&](std::ostream& o) { o << j.dump(2) << '\n'; });
  return out;
}

} // namespace cemdem
