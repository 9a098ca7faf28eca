#include "gap/report.h"

#include "dem/atomic_file.h"
#include "dem/gnuplot.h"
#include "gap/observables.h"
#include "gap/selection.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace cemdem::gap {

namespace fs = std::filesystem;

std::string significant(double v, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

namespace {

std::string verdict_sentence(const DiagnosisReport& r) {
  return r.diagnosis.explanation;
}

void write_where(std::ostream& o, const DiagnosisReport& r) {
  o << "## Where the model misses\n\n"
    << "Gap = the residual of the baseline (every effect off) over sqrt(u_ref² + sem²), "
       "0 for a bound that holds; rows ranked by |gap|.\n\n"
    << "| rank | condition | observable | regime | reference | baseline (mean ± sem) | gap [σ] "
       "| use |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  std::vector<std::size_t> order(r.rows.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(r.rows[a].gap_before) > std::abs(r.rows[b].gap_before);
  });
  for (std::size_t i = 0; i < order.size(); ++i) {
    const RowResult& x = r.rows[order[i]];
    const std::string rel = x.row.kind == ReferenceKind::value         ? "= "
                            : x.row.kind == ReferenceKind::lower_bound ? "≥ "
                                                                       : "≤ ";
    o << "| " << i + 1 << " | " << x.row.condition.label() << " | " << x.row.observable << " | "
      << regime_of(x.row.observable) << " | " << rel << significant(x.row.value) << " ± "
      << significant(x.row.uncertainty, 2) << " | " << significant(x.baseline.mean) << " ± "
      << significant(x.baseline.sem, 2) << " | " << significant(x.gap_before, 3) << " | "
      << (x.calibrate ? "calibrate" : "held out") << " |\n";
  }
  // By regime: the root mean square of the gaps.
  std::map<std::string, std::pair<double, int>> regime;
  for (const RowResult& x : r.rows) {
    auto& g = regime[regime_of(x.row.observable)];
    g.first += x.gap_before * x.gap_before;
    ++g.second;
  }
  o << "\n| regime | rows | rms gap [σ] |\n|---|---|---|\n";
  for (const auto& [name, g] : regime)
    o << "| " << name << " | " << g.second << " | " << significant(std::sqrt(g.first / g.second), 3)
      << " |\n";
  o << "\n![gaps](gap_bars.png)\n\n";
}

void write_which(std::ostream& o, const DiagnosisReport& r) {
  o << "## Which effect\n\n**" << verdict_sentence(r) << "**\n\n"
    << "Evidence: ln Z, the Laplace/grid marginal likelihood of the calibration rows "
       "under a uniform prior on each magnitude; BIC = χ² + k ln n. Explained share = "
       "1 − χ²/χ²(no effect).\n\n"
    << "| rank | effects | magnitudes (± σ) | χ² | n | BIC | ln Z | explained |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  int rank = 1;
  for (const Fit& f : r.diagnosis.ranked) {
    std::string mags;
    for (std::size_t k = 0; k < f.magnitudes.size(); ++k) {
      const Magnitude& m = f.magnitudes[k];
      mags += (k ? ", " : "") + significant(m.value, 3) +
              (m.binary ? std::string(" (on/off)") : " ± " + significant(m.sigma, 2)) +
              (m.at_bound ? " (interval at a bound)" : "");
    }
    o << "| " << rank++ << " | " << (f.magnitudes.empty() ? "(none: baseline)" : f.name()) << " | "
      << mags << " | " << significant(f.chi2, 4) << " | " << f.n << " | " << significant(f.bic, 4)
      << " | " << significant(f.ln_z, 4) << " | " << significant(100 * f.explained, 3) << " % |\n";
  }
  o << "\nFingerprints (change of each calibration row at the top of each effect's prior, in "
       "units of its σ) and their cosines:\n\n![fingerprints](fingerprints.png)\n\n";
  if (!r.diagnosis.cosine.empty()) {
    o << "| |";
    for (const Response& e : r.responses)
      o << ' ' << e.effect << " |";
    o << "\n|---|";
    for (std::size_t k = 0; k < r.responses.size(); ++k)
      o << "---|";
    o << '\n';
    for (std::size_t a = 0; a < r.responses.size(); ++a) {
      o << "| " << r.responses[a].effect << " |";
      for (std::size_t b = 0; b < r.responses.size(); ++b)
        o << ' ' << significant(r.diagnosis.cosine[a][b], 2) << " |";
      o << '\n';
    }
    o << '\n';
  }
}

void write_how_far(std::ostream& o, const DiagnosisReport& r) {
  o << "## How far it closes the gap on held-out rows\n\n";
  if (r.chosen.empty()) {
    o << "No effect was carried to the held-out rows (verdict above).\n\n";
    return;
  }
  o << "Runs with ";
  for (std::size_t k = 0; k < r.chosen.size(); ++k)
    o << (k ? " and " : "") << r.chosen[k] << " = " << significant(r.chosen_magnitudes[k], 3);
  o << " on the rows never used in the fit (" << (r.hold_out.empty() ? "none" : r.hold_out)
    << "):\n\n| condition | observable | reference | before | after (measured) | gap before [σ] "
       "| gap after [σ] | shrinkage |\n|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const RowResult& x : r.rows) {
    if (x.calibrate || !x.fitted_measured)
      continue;
    any = true;
    o << "| " << x.row.condition.label() << " | " << x.row.observable << " | "
      << significant(x.row.value) << " | " << significant(x.baseline.mean) << " ± "
      << significant(x.baseline.sem, 2) << " | " << significant(x.fitted.mean) << " ± "
      << significant(x.fitted.sem, 2) << " | " << significant(x.gap_before, 3) << " | "
      << significant(x.gap_after, 3) << " | "
      << (x.gap_before != 0
              ? significant(100 * (1 - std::abs(x.gap_after) / std::abs(x.gap_before)), 3) + " %"
              : std::string("(no gap)"))
      << " |\n";
  }
  if (!any)
    o << "| (no held-out rows) | | | | | | | |\n";
  o << "\nCalibration rows, as the fit predicts them at the fitted magnitude (interpolated "
       "between the response runs):\n\n| condition | observable | reference | baseline | "
       "predicted | gap before [σ] | gap after [σ] |\n|---|---|---|---|---|---|---|\n";
  for (const RowResult& x : r.rows)
    if (x.calibrate)
      o << "| " << x.row.condition.label() << " | " << x.row.observable << " | "
        << significant(x.row.value) << " | " << significant(x.baseline.mean) << " | "
        << significant(x.predicted) << " | " << significant(x.gap_before, 3) << " | "
        << significant(x.gap_after, 3) << " |\n";
  o << "\n![q](q_axial_strain.png) ![Vs](vs_sigma.png)\n\n";
}

// One bar pair per reference row, labelled by observable and cement content.
void write_gap_bars_data(const DiagnosisReport& r, const fs::path& file) {
  write_atomically(file, [&](std::ostream& o) {
    o << "row,gap_before,gap_after,label\n";
    for (std::size_t k = 0; k < r.rows.size(); ++k)
      o << k + 1 << ',' << r.rows[k].gap_before << ',' << r.rows[k].gap_after << ",\""
        << r.rows[k].row.observable << " "
        << significant(100 * r.rows[k].row.condition.cement_content, 3) << "%"
        << (r.rows[k].calibrate ? "" : " (held out)") << "\"\n";
  });
}

// Fingerprint matrix: effect rows, calibration-row columns (gnuplot matrix).
void write_fingerprints_data(const DiagnosisReport& r, const fs::path& file) {
  write_atomically(file, [&](std::ostream& o) {
    for (const Response& e : r.responses) {
      const std::size_t top = e.magnitudes.size() - 1;
      for (std::size_t t = 0; t < r.rows.size(); ++t) {
        const double s = std::hypot(r.rows[t].row.uncertainty, r.rows[t].baseline.sem);
        o << (t ? " " : "") << (r.rows[t].calibrate ? (e.mean[top][t] - e.mean[0][t]) / s : 0.0);
      }
      o << '\n';
    }
  });
}

// The run of row k: variant 0 the baseline, 1 the fitted one (empty when not run).
fs::path run_dir(const DiagnosisReport& r, std::size_t k, int variant) {
  return variant == 0               ? r.baseline_dirs[k]
         : k < r.fitted_dirs.size() ? r.fitted_dirs[k]
                                    : fs::path();
}

// Curves of the triaxial rows (replicate 0): baseline, and fitted where run.
std::vector<std::string> q_curves(const DiagnosisReport& r, std::map<fs::path, bool>& seen) {
  std::vector<std::string> curves;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const RowResult& x = r.rows[k];
    if (x.row.condition.test == "isotropic vs")
      continue;
    for (int variant = 0; variant < 2; ++variant) {
      const fs::path d = run_dir(r, k, variant);
      if (d.empty() || seen[d] || !fs::exists(d / "history.csv"))
        continue;
      seen[d] = true;
      const auto col = csv_columns(d / "history.csv");
      if (!col.count("axial_strain") || !col.count("q") || !col.count("inertial_number"))
        continue;
      std::ostringstream c;
      c << quoted(d / "history.csv") << " every ::1 using ($" << col.at("inertial_number")
        << ">0 ? 100*$" << col.at("axial_strain") << " : 1/0):($" << col.at("q")
        << "/1000) with lines lw 2 " << (variant ? "dt 2 " : "") << "title '"
        << x.row.condition.label() << (variant ? " (fitted)" : " (baseline)") << "'";
      curves.push_back(c.str());
    }
  }
  return curves;
}

// Vs against stress: reference points (the first curve, when there are
// any), baseline and fitted probes.
struct VsCurves {
  std::vector<std::string> curves;
  std::size_t reference_points = 0;
  bool has_runs() const { return curves.size() > (reference_points > 0 ? 1u : 0u); }
};

VsCurves vs_curves(const DiagnosisReport& r, const fs::path& data, std::map<fs::path, bool>& seen) {
  VsCurves vs;
  write_atomically(data / "vs_reference.csv", [&](std::ostream& o) {
    o << "p,vs,uncertainty\n";
    for (const RowResult& x : r.rows)
      if (x.row.observable == "vs" && x.row.kind == ReferenceKind::value) {
        o << x.row.condition.confining_pressure.front() << ',' << x.row.value << ','
          << x.row.uncertainty << '\n';
        ++vs.reference_points;
      }
  });
  if (vs.reference_points > 0)
    vs.curves.push_back(quoted(data / "vs_reference.csv") +
                        " every ::1 using ($1/1000):2:3 with yerrorbars pt 7 title 'reference'");
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const RowResult& x = r.rows[k];
    if (x.row.condition.test != "isotropic vs")
      continue;
    for (int variant = 0; variant < 2; ++variant) {
      const fs::path d = run_dir(r, k, variant);
      if (d.empty() || seen[d])
        continue;
      seen[d] = true;
      const fs::path f =
          data / ("vs_" + std::to_string(k) + "_" + std::to_string(variant) + ".csv");
      const RunObservables ob = read_run_observables(d);
      write_atomically(f, [&](std::ostream& o) {
        o << "p,vs\n";
        for (const VsProbe& p : ob.probes)
          if (!p.during_shear)
            o << p.p << ',' << p.vs << '\n';
      });
      vs.curves.push_back(quoted(f) + " every ::1 using ($1/1000):2 with linespoints lw 2 " +
                          (variant ? "dt 2 " : "") + "title '" + x.row.condition.label() +
                          (variant ? " (fitted)'" : " (baseline)'"));
    }
  }
  return vs;
}

// `plot` of every curve, one per continued line.
void plot_all(std::ostream& o, const std::vector<std::string>& curves) {
  o << "plot " << curves.front();
  for (std::size_t k = 1; k < curves.size(); ++k)
    o << ", \\\n  " << curves[k];
  o << '\n';
}

void write_figures(const DiagnosisReport& r, const fs::path& dir) {
  const fs::path data = dir / "data";
  fs::create_directories(data);
  write_gap_bars_data(r, data / "gaps.csv");
  write_fingerprints_data(r, data / "fingerprints.dat");
  std::map<fs::path, bool> seen;
  const std::vector<std::string> curves = q_curves(r, seen);
  const VsCurves vs = vs_curves(r, data, seen);
  const bool has_vs = vs.has_runs();
  std::vector<fs::path> pngs = {dir / "gap_bars.png", dir / "fingerprints.png"};
  if (!curves.empty())
    pngs.push_back(dir / "q_axial_strain.png");
  if (has_vs)
    pngs.push_back(dir / "vs_sigma.png");
  const bool drawn = run_gnuplot(dir / "report.gp", pngs, [&](std::ostream& o) {
    o << "set datafile separator ','\nset terminal pngcairo size 1000,600\nset grid\n"
      << png_output(pngs[0]) << "set style data histograms\nset style fill solid 0.6\n"
      << "set ylabel 'gap [sigma]'\nset xtics rotate by -35 left noenhanced\n"
      << "set bmargin 12\nplot " << quoted(data / "gaps.csv")
      << " every ::1 using 2:xtic(4) title 'baseline', '' every ::1 using 3 title 'fitted'\n"
      << "set xtics norotate\nset bmargin\n"
      << "unset style\nset style data lines\nset datafile separator whitespace\n"
      << png_output(pngs[1]) << "set xlabel 'reference row'\nset ylabel 'effect'\n"
      << "set ytics (";
    for (std::size_t k = 0; k < r.responses.size(); ++k)
      o << (k ? ", " : "") << "'" << r.responses[k].effect << "' " << k;
    o << ")\nset palette defined (-1 'blue', 0 'white', 1 'red')\nset cbrange [-5:5]\n"
      << "set cblabel 'change at the top magnitude [sigma]'\n"
      << "plot " << quoted(data / "fingerprints.dat") << " matrix with image notitle\n"
      << "set ytics auto\nunset cblabel\nset datafile separator ','\n";
    if (!curves.empty()) {
      o << png_output(dir / "q_axial_strain.png")
        << "set xlabel 'axial strain [%]'\nset ylabel 'q [kPa]'\n";
      plot_all(o, curves);
    }
    if (has_vs) {
      o << png_output(dir / "vs_sigma.png")
        << "set logscale xy\nset xlabel 'confining stress [kPa]'\nset ylabel 'Vs [m/s]'\n";
      plot_all(o, vs.curves);
    }
  });
  if (!drawn)
    std::cerr << "cemdem: note: figures not drawn (gnuplot missing or failed); the script is "
              << (dir / "report.gp").string() << '\n';
}

} // namespace

void write_report(const DiagnosisReport& r, const fs::path& dir) {
  fs::create_directories(dir);
  write_figures(r, dir);
  write_atomically(dir / "gap.json", [&](std::ostream& o) { o << to_json(r).dump(2) << '\n'; });
  write_atomically(dir / "report.md", [&](std::ostream& o) {
    o << "# Sim-to-real gap diagnosis\n\n"
      << "Calibrate on: `" << (r.calibrate_on.empty() ? "all rows" : r.calibrate_on)
      << "`; held out: `" << (r.hold_out.empty() ? "none" : r.hold_out) << "`. Candidate "
      << "effects: ";
    for (std::size_t k = 0; k < r.candidates.size(); ++k)
      o << (k ? ", " : "") << r.candidates[k].name << " [" << significant(r.candidates[k].prior_low)
        << ", " << significant(r.candidates[k].prior_high) << "]";
    for (const auto& [name, why] : r.dropped)
      o << "; " << name << " left out: its runs failed (" << why << ")";
    o << ". Runs made " << r.runs_made << ", reused from the cache " << r.runs_reused
      << "; wall time " << significant(r.wall_time, 4) << " s.\n\n";
    write_where(o, r);
    write_which(o, r);
    write_how_far(o, r);
    o << "Machine-readable: gap.json. Definitions of the observables: gap/README.md.\n";
  });
}

} // namespace cemdem::gap
