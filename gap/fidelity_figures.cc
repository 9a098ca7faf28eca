// The campaign on one page: the plots a reader sets beside a study's
// figures, every condition of the fidelity report in each.
//
//   q–εa          εv–εa            broken bonds–εa
//   shear/normal  Vs–p (isotropic) Vs/Vs0–εa (during shear)
//
// The curves come from each run's history.csv (its shear rows: those with a
// nonzero inertial number, as gap/report.cc draws them) and vs.csv.

#include "gap/fidelity.h"

#include "dem/atomic_file.h"
#include "dem/gnuplot.h"
#include "gap/observables.h"

#include <iostream>
#include <set>
#include <sstream>

namespace cemdem::gap {

namespace fs = std::filesystem;

namespace {

struct Panel {
  std::string title, xlabel, ylabel;
  std::string logscale; // the axes on a log scale: "", "y" or "xy"
  std::vector<std::string> curves;
};

// gnuplot's value of column `name` ("$7").
std::string column(const std::map<std::string, int>& col, const char* name) {
  std::string s(1, '$');
  s += std::to_string(col.at(name));
  return s;
}

// `using` of a history column during shear, εa in per cent on x.
std::string shear_using(const std::map<std::string, int>& col, const std::string& y) {
  std::ostringstream s;
  s << "using (" << column(col, "inertial_number") << ">0 ? 100*" << column(col, "axial_strain")
    << " : 1/0):(" << y << ")";
  return s.str();
}

std::string title(const FidelityRun& run) {
  return " with lines lw 2 title '" + run.label + "' noenhanced";
}

void history_panels(const FidelityRun& run, std::vector<Panel>& p) {
  const fs::path h = run.dir / "history.csv";
  const auto col = csv_columns(h);
  for (const char* c : {"axial_strain", "q", "volumetric_strain", "inertial_number"})
    if (!col.count(c))
      return;
  const std::string f = quoted(h) + " every ::1 ";
  auto c = [&](const char* name) { return column(col, name); };
  p[0].curves.push_back(f + shear_using(col, c("q") + "/1000") + title(run));
  p[1].curves.push_back(f + shear_using(col, "100*" + c("volumetric_strain")) + title(run));
  if (run.cement_content == 0 || !col.count("bonds_intact") || !col.count("bonds_broken_normal") ||
      !col.count("bonds_broken_shear"))
    return;
  std::ostringstream broken, all;
  broken << '(' << c("bonds_broken_normal") << '+' << c("bonds_broken_shear") << ')';
  all << '(' << c("bonds_intact") << '+' << broken.str() << ')';
  p[2].curves.push_back(
      f + shear_using(col, all.str() + ">0 ? " + broken.str() + "/" + all.str() + " : 1/0") +
      title(run));
  p[3].curves.push_back(f +
                        shear_using(col, c("bonds_broken_normal") + ">0 ? " +
                                             c("bonds_broken_shear") + "/" +
                                             c("bonds_broken_normal") + " : 1/0") +
                        title(run));
}

void probe_panels(const FidelityRun& run, const fs::path& data, std::size_t index,
                  std::vector<Panel>& p) {
  if (!fs::exists(run.dir / "vs.csv"))
    return;
  const RunObservables ob = read_run_observables(run.dir);
  double vs0 = 0;
  for (const VsProbe& v : ob.probes)
    if (v.during_shear && std::abs(v.axial_strain) <= 1e-6)
      vs0 = v.vs;
  const fs::path f = data / ("vs_" + std::to_string(index) + ".csv");
  bool isotropic = false, shear = false;
  write_atomically(f, [&](std::ostream& o) {
    o << "p,vs,axial_strain,vs_over_initial,during_shear\n";
    for (const VsProbe& v : ob.probes) {
      if (v.vs <= 0)
        continue;
      isotropic = isotropic || !v.during_shear;
      shear = shear || (v.during_shear && vs0 > 0);
      o << v.p << ',' << v.vs << ',' << v.axial_strain << ',' << (vs0 > 0 ? v.vs / vs0 : 0.0) << ','
        << (v.during_shear ? 1 : 0) << '\n';
    }
  });
  const std::string src = quoted(f) + " every ::1 ";
  if (isotropic && !shear)
    p[4].curves.push_back(src + "using ($5==0 ? $1/1000 : 1/0):2 with linespoints lw 2 title '" +
                          run.label + "' noenhanced");
  if (shear)
    p[5].curves.push_back(src + "using ($5==1 ? 100*$3 : 1/0):4 with linespoints lw 2 title '" +
                          run.label + "' noenhanced");
}

} // namespace

std::vector<std::string> write_fidelity_figures(const FidelityReport& r, const fs::path& dir) {
  const fs::path data = dir / "data";
  fs::create_directories(data);
  std::vector<Panel> p = {
      {"deviator stress", "axial strain [%]", "q [kPa]", "", {}},
      {"volume change (compression > 0)", "axial strain [%]", "volumetric strain [%]", "", {}},
      {"broken bonds", "axial strain [%]", "broken / installed [-]", "", {}},
      {"failure mode", "axial strain [%]", "broken in shear / in tension [-]", "y", {}},
      {"Vs under isotropic stress", "mean stress p [kPa]", "Vs [m/s]", "xy", {}},
      {"Vs during shear", "axial strain [%]", "Vs / Vs(0) [-]", "", {}},
  };
  // One curve per cement content in the panels of the shear: the triaxial
  // run's, or the Vs-during-shear run's where the campaign has no triaxial.
  std::set<double> triaxial;
  for (const FidelityRun& run : r.runs)
    if (run.test == "triaxial")
      triaxial.insert(run.cement_content);
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    const FidelityRun& run = r.runs[k];
    if (run.test == "triaxial" || (run.test == "shear vs" && !triaxial.count(run.cement_content)))
      history_panels(run, p);
    probe_panels(run, data, k, p);
  }
  bool any = false;
  for (const Panel& q : p)
    any = any || !q.curves.empty();
  if (!any)
    return {};
  const fs::path png = dir / "campaign.png";
  const bool drawn = run_gnuplot(dir / "campaign.gp", {png}, [&](std::ostream& o) {
    o << "set datafile separator ','\nset terminal pngcairo size 1800,1000 font ',10'\n"
      << png_output(png) << "set multiplot layout 2,3\nset grid\nset key top left font ',8'\n";
    for (const Panel& q : p) {
      o << "set title '" << q.title << "'\nset xlabel '" << q.xlabel << "'\nset ylabel '"
        << q.ylabel << "'\n"
        << "unset logscale\n"
        << (q.logscale.empty() || q.curves.empty() ? "" : "set logscale " + q.logscale + "\n");
      if (q.curves.empty()) {
        // An empty panel keeps the layout: the campaign has no run for it.
        o << "unset key\nset label 1 'no run of the campaign' at graph 0.3, 0.5\n"
          << "plot [0:1][0:1] 1/0 notitle\nunset label 1\nset key\n";
        continue;
      }
      o << "plot " << q.curves.front();
      for (std::size_t k = 1; k < q.curves.size(); ++k)
        o << ", \\\n  " << q.curves[k];
      o << '\n';
    }
    o << "unset multiplot\n";
  });
  if (!drawn) {
    std::cerr << "cemdem: note: figures not drawn (gnuplot missing or failed); the script is "
              << (dir / "campaign.gp").string() << '\n';
    return {};
  }
  return {"campaign.png"};
}

} // namespace cemdem::gap
