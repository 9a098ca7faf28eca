#include "triaxial/swave_output.h"

#include "base/error.h"
#include "dem/atomic_file.h"
#include "dem/state_archive.h"
#include "triaxial/power_law_fit.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <span>
#include <sstream>

namespace cemdem {

namespace {

std::string probe_name(int id) {
  std::ostringstream s;
  s << "probe_" << std::setw(3) << std::setfill('0') << id;
  return s.str();
}

// Runs a gnuplot script; a missing or failing gnuplot leaves a note.
void run_gnuplot(const std::filesystem::path& script) {
  const std::string cmd = "gnuplot " + script.string() + " > /dev/null 2>&1";
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0 || std::system(cmd.c_str()) != 0)
    std::cerr << "cemdem: note: plot not drawn (gnuplot missing or failed); the script is "
              << script.string() << '\n';
}

double json_number(double x) {
  return std::isfinite(x) ? x : 0.0;
}

// A checkpoint's copy of the probes so far: every field, the doubles to
// the bit (JSON writes the shortest form that reads back the same), a
// non-finite one as null.
nlohmann::json exact(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}
double exact_from(const nlohmann::json& j) {
  return j.is_null() ? std::nan("") : j.get<double>();
}
nlohmann::json exact(std::span<const double> v) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : v)
    j.push_back(exact(x));
  return j;
}
std::vector<double> exact_vector(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j)
    v.push_back(exact_from(x));
  return v;
}
nlohmann::json exact(const CellState& c) {
  return {exact(c.height), exact(c.volume), exact(c.sigma_axial), exact(c.sigma_radial)};
}
CellState cell_state_from(const nlohmann::json& j) {
  return {exact_from(j.at(0)), exact_from(j.at(1)), exact_from(j.at(2)), exact_from(j.at(3))};
}
nlohmann::json exact(const PairVelocities& v) {
  return {{"velocity", exact(v.velocity)}, {"mean", exact(v.mean)}, {"valid", v.valid}};
}
PairVelocities pair_velocities_from(const nlohmann::json& j) {
  return {exact_vector(j.at("velocity")), exact_from(j.at("mean")),
          j.at("valid").get<std::size_t>()};
}

} // namespace

SwaveOutput::SwaveOutput(std::filesystem::path dir) : dir_(std::move(dir)) {}

void SwaveOutput::save(StateArchive& a) const {
  nlohmann::json rows = nlohmann::json::array();
  for (const Row& w : rows_) {
    const ProbeAnalysis& an = w.analysis;
    const StaticShear& st = w.static_shear;
    nlohmann::json sweep = nlohmann::json::array();
    for (const auto& [f, r] : w.sweep)
      sweep.push_back({exact(f), exact(r)});
    rows.push_back(
        {{"id", w.id},
         {"stage", w.info.stage},
         {"during_shear", w.info.during_shear},
         {"history", w.info.history},
         {"cement_content", exact(w.info.cement_content)},
         {"state", exact(w.info.state)},
         {"axial_strain", exact(w.info.axial_strain)},
         {"time", exact(w.info.time)},
         {"frequency", exact(w.frequency)},
         {"arrival", exact(an.arrival)},
         {"distance", exact(an.distance)},
         {"delay_sts", exact(an.delay_sts)},
         {"delay_cc", exact(an.delay_cc)},
         {"vs_sts", exact(an.vs_sts)},
         {"vs_cc", exact(an.vs_cc)},
         {"ls", exact(std::vector<double>{an.vs_sts_ls, an.vs_cc_ls, an.vs_sts_std, an.vs_cc_std,
                                          an.vs, an.response})},
         {"picks_disagree", an.picks_disagree},
         {"sweep", sweep},
         {"snapshots", w.snapshots},
         {"rest_speed", exact(w.rest_speed)},
         {"ambient_peak", exact(w.ambient_peak)},
         {"bonds_broken", w.bonds_broken},
         {"static_shear",
          {exact(st.strain), exact(st.modulus), exact(st.density), exact(st.vs), st.grains}},
         {"rested", exact(w.rested)},
         {"recorded", exact(w.recorded)},
         {"mobilised_contacts", exact(w.mobilised_contacts)},
         {"steps", w.steps}});
  }
  ArchiveScope s(a, "swave_output");
  a.put_string("probes", rows.dump());
}

void SwaveOutput::load(const StateArchive& a) {
  ArchiveScope s(a, "swave_output");
  rows_.clear();
  if (!a.contains("probes")) // a checkpoint of a run that had not probed
    return;
  try {
    for (const auto& j : nlohmann::json::parse(a.get_string("probes"))) {
      Row w{};
      w.id = j.at("id").get<int>();
      w.info.stage = j.at("stage").get<std::size_t>();
      w.info.during_shear = j.at("during_shear").get<bool>();
      w.info.history = j.at("history").get<std::string>();
      w.info.cement_content = exact_from(j.at("cement_content"));
      w.info.state = cell_state_from(j.at("state"));
      w.info.axial_strain = exact_from(j.at("axial_strain"));
      w.info.time = exact_from(j.at("time"));
      w.frequency = exact_from(j.at("frequency"));
      ProbeAnalysis& an = w.analysis;
      an.arrival = exact_vector(j.at("arrival"));
      an.distance = exact_vector(j.at("distance"));
      an.delay_sts = exact_vector(j.at("delay_sts"));
      an.delay_cc = exact_vector(j.at("delay_cc"));
      an.vs_sts = pair_velocities_from(j.at("vs_sts"));
      an.vs_cc = pair_velocities_from(j.at("vs_cc"));
      const std::vector<double> ls = exact_vector(j.at("ls"));
      an.vs_sts_ls = ls.at(0);
      an.vs_cc_ls = ls.at(1);
      an.vs_sts_std = ls.at(2);
      an.vs_cc_std = ls.at(3);
      an.vs = ls.at(4);
      an.response = ls.at(5);
      an.picks_disagree = j.at("picks_disagree").get<bool>();
      for (const auto& f : j.at("sweep"))
        w.sweep.push_back({exact_from(f.at(0)), exact_from(f.at(1))});
      w.snapshots = j.at("snapshots").get<std::vector<std::size_t>>();
      w.rest_speed = exact_from(j.at("rest_speed"));
      w.ambient_peak = exact_from(j.at("ambient_peak"));
      w.bonds_broken = j.at("bonds_broken").get<std::size_t>();
      const auto& st = j.at("static_shear");
      w.static_shear = {exact_from(st.at(0)), exact_from(st.at(1)), exact_from(st.at(2)),
                        exact_from(st.at(3)), st.at(4).get<std::size_t>()};
      w.rested = cell_state_from(j.at("rested"));
      w.recorded = cell_state_from(j.at("recorded"));
      w.mobilised_contacts = exact_from(j.at("mobilised_contacts"));
      w.steps = j.at("steps").get<std::size_t>();
      if (w.id != static_cast<int>(rows_.size()) + 1 || w.analysis.arrival.empty())
        throw Error("probe " + std::to_string(w.id) + " out of order");
      rows_.push_back(std::move(w));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(a.description() + ": swave_output/probes: " + e.what());
  } catch (const Error& e) {
    throw Error(a.description() + ": swave_output/probes: " + e.what());
  }
}

int SwaveOutput::add(const ProbeInfo& info, const ProbeOutcome& o) {
  const int id = static_cast<int>(rows_.size()) + 1;
  rows_.push_back({id, info, o.frequency, o.analysis, o.sweep, o.snapshots, o.rest_speed,
                   o.ambient_peak, o.bonds_broken, o.static_shear, o.rested, o.recorded,
                   o.mobilised_contacts, o.steps});
  const auto sw = dir_ / "swave";
  std::filesystem::create_directories(sw);
  const std::string name = probe_name(id);
  const ProbeTraces& tr = o.traces;
  const std::size_t n = tr.ux.size();
  write_atomically(sw / (name + ".csv"), [&](std::ostream& out) {
    out << std::setprecision(10) << "t,source_ux,source_vx";
    for (std::size_t r = 0; r < n; ++r)
      out << ",r" << r + 1 << "_ux,r" << r + 1 << "_vx";
    out << '\n';
    for (std::size_t k = 0; k < tr.size(); ++k) {
      out << tr.t[k] << ',' << tr.source_ux[k] << ',' << tr.source_vx[k];
      for (std::size_t r = 0; r < n; ++r)
        out << ',' << tr.ux[r][k] << ',' << tr.vx[r][k];
      out << '\n';
    }
  });
  double peak = 0;
  for (double u : tr.source_ux)
    peak = std::max(peak, std::abs(u));
  const auto script = sw / (name + ".gp");
  write_atomically(script, [&](std::ostream& g) {
    g << "set datafile separator ','\nset terminal pngcairo size 800,900\nset grid\n"
      << "set output '" << (sw / (name + ".png")).string() << "'\n"
      << "set xlabel 'time [ms]'\nset ylabel 'normalised x displacement (offset)'\n"
      << "set title 'probe " << id << ": " << o.frequency << " Hz, Vs = " << std::setprecision(4)
      << o.analysis.vs << " m/s (cross-correlation)'\nset key outside right\n"
      << "plot '" << (sw / (name + ".csv")).string() << "' every ::1 using (1000*$1):($2/"
      << (peak > 0 ? peak : 1.0) << ") with lines lw 2 title 'source'";
    for (std::size_t r = 0; r < n; ++r) {
      g << ", '" << (sw / (name + ".csv")).string() << "' every ::1 using (1000*$1):($" << 4 + 2 * r
        << '/' << (peak > 0 ? peak : 1.0) << " - " << r + 1 << ") with lines lw 2 title 'R" << r + 1
        << "'";
      if (o.analysis.arrival[r] >= 0)
        g << ", '+' using (" << 1000 * o.analysis.arrival[r] << "):(-" << r + 1
          << ") every ::0::0 with points pt 7 lc rgb 'black' notitle";
    }
    g << '\n';
  });
  run_gnuplot(script);
  write_vs_csv();
  if (o.bonds_broken > 0)
    std::cerr << "cemdem: warning: probe " << id << " broke " << o.bonds_broken
              << " bonds: lower its amplitude to keep it elastic\n";
  const ProbeAnalysis& a = o.analysis;
  if (a.picks_disagree)
    std::cerr << "cemdem: warning: probe " << id << " (" << o.frequency
              << " Hz): the picks disagree, start-to-start " << std::setprecision(4) << a.vs_sts_ls
              << " +- " << a.vs_sts_std << " m/s against cross-correlation " << a.vs_cc_ls << " +- "
              << a.vs_cc_std
              << " m/s; the pulse's wavelength (Vs/f) should be a few D50 and well under the "
                 "specimen's height (README, Shear-wave probes)\n";
  return id;
}

void SwaveOutput::write_vs_csv() const {
  const std::size_t n = rows_.empty() ? 0 : rows_.front().analysis.arrival.size();
  write_atomically(dir_ / "vs.csv", [&](std::ostream& o) {
    o << std::setprecision(10)
      << "probe,stage,during_shear,history,cement_content,time,p,sigma_axial,sigma_radial,"
         "axial_strain,frequency,vs,vs_start_to_start,vs_start_to_start_std,"
         "vs_cross_correlation,vs_cross_correlation_std,picks_disagree,vs_start_to_start_pairs,"
         "vs_cross_correlation_pairs,response,vs_static,static_shear_modulus,static_density,"
         "static_strain";
    for (std::size_t r = 0; r < n; ++r)
      o << ",arrival_" << r + 1;
    for (std::size_t r = 0; r + 1 < n; ++r)
      o << ",distance_" << r + 1 << r + 2;
    for (std::size_t r = 0; r + 1 < n; ++r)
      o << ",travel_time_sts_" << r + 1 << r + 2;
    for (std::size_t r = 0; r + 1 < n; ++r)
      o << ",travel_time_cc_" << r + 1 << r + 2;
    o << ",sigma_axial_rested,sigma_radial_rested,sigma_axial_recorded,sigma_radial_recorded,"
         "mobilised_contacts\n";
    for (const Row& w : rows_) {
      const ProbeAnalysis& a = w.analysis;
      o << w.id << ',' << w.info.stage << ',' << (w.info.during_shear ? 1 : 0) << ','
        << w.info.history << ',' << w.info.cement_content << ',' << w.info.time << ','
        << w.info.state.p() << ',' << w.info.state.sigma_axial << ',' << w.info.state.sigma_radial
        << ',' << w.info.axial_strain << ',' << w.frequency << ',' << a.vs << ',' << a.vs_sts_ls
        << ',' << a.vs_sts_std << ',' << a.vs_cc_ls << ',' << a.vs_cc_std << ','
        << (a.picks_disagree ? 1 : 0) << ',' << a.vs_sts.mean << ',' << a.vs_cc.mean << ','
        << a.response << ',' << w.static_shear.vs << ',' << w.static_shear.modulus << ','
        << w.static_shear.density << ',' << w.static_shear.strain;
      for (double t : a.arrival)
        o << ',' << t;
      for (double d : a.distance)
        o << ',' << d;
      for (double t : a.delay_sts)
        o << ',' << t;
      for (double t : a.delay_cc)
        o << ',' << t;
      o << ',' << w.rested.sigma_axial << ',' << w.rested.sigma_radial << ','
        << w.recorded.sigma_axial << ',' << w.recorded.sigma_radial << ',' << w.mobilised_contacts
        << '\n';
    }
  });
}

nlohmann::json SwaveOutput::summary() const {
  nlohmann::json j;
  j["probes"] = nlohmann::json::array();
  std::map<std::pair<std::string, double>, std::vector<const Row*>> groups;
  for (const Row& w : rows_) {
    j["probes"].push_back({{"id", w.id},
                           {"stage", w.info.stage},
                           {"during_shear", w.info.during_shear},
                           {"history", w.info.history},
                           {"cement_content", w.info.cement_content},
                           {"p", w.info.state.p()},
                           {"axial_strain", w.info.axial_strain},
                           {"frequency", w.frequency},
                           {"vs", w.analysis.vs},
                           {"vs_pick", "cross-correlation"},
                           {"vs_start_to_start", w.analysis.vs_sts_ls},
                           {"vs_start_to_start_std", w.analysis.vs_sts_std},
                           {"vs_cross_correlation", w.analysis.vs_cc_ls},
                           {"vs_cross_correlation_std", w.analysis.vs_cc_std},
                           {"picks_disagree", w.analysis.picks_disagree},
                           {"vs_static", w.static_shear.vs},
                           {"static_shear_modulus", w.static_shear.modulus},
                           {"static_strain", w.static_shear.strain},
                           {"vs_start_to_start_pairs", w.analysis.vs_sts.mean},
                           {"vs_cross_correlation_pairs", w.analysis.vs_cc.mean},
                           {"pairs_start_to_start", w.analysis.vs_sts.velocity},
                           {"pairs_cross_correlation", w.analysis.vs_cc.velocity},
                           {"response", w.analysis.response},
                           {"rest_speed", w.rest_speed},
                           {"ambient_peak", w.ambient_peak},
                           {"sigma_axial_rested", w.rested.sigma_axial},
                           {"sigma_radial_rested", w.rested.sigma_radial},
                           {"sigma_axial_recorded", w.recorded.sigma_axial},
                           {"sigma_radial_recorded", w.recorded.sigma_radial},
                           {"mobilised_contacts", w.mobilised_contacts},
                           {"bonds_broken", w.bonds_broken},
                           {"steps", w.steps},
                           {"sweep", w.sweep},
                           {"snapshots", w.snapshots}});
    if (!w.info.during_shear)
      groups[{w.info.history, w.info.cement_content}].push_back(&w);
  }
  std::size_t disagree = 0;
  for (const Row& w : rows_)
    disagree += w.analysis.picks_disagree ? 1 : 0;
  j["vs_pick"] = "cross-correlation";
  j["picks_disagree"] = disagree;
  j["fits"] = nlohmann::json::array();
  for (const auto& [key, rows] : groups) {
    for (const std::string method : {"start-to-start", "cross-correlation", "static"}) {
      std::vector<double> p, v;
      for (const Row* w : rows) {
        const double vs = method == "start-to-start"      ? w->analysis.vs_sts_ls
                          : method == "cross-correlation" ? w->analysis.vs_cc_ls
                                                          : w->static_shear.vs;
        if (vs > 0 && w->info.state.p() > 0) {
          p.push_back(w->info.state.p());
          v.push_back(vs);
        }
      }
      bool distinct = false;
      for (double x : p)
        distinct = distinct || std::abs(x - p.front()) > 1e-3 * p.front();
      if (p.size() < 2 || !distinct)
        continue;
      const PowerLawFit f = fit_power_law(p, v);
      j["fits"].push_back({{"history", key.first},
                           {"cement_content", key.second},
                           {"method", method},
                           {"alpha", f.alpha},
                           {"beta", f.beta},
                           {"alpha_std", json_number(f.alpha_std)},
                           {"beta_std", json_number(f.beta_std)},
                           {"r2", f.r2},
                           {"points", f.points},
                           {"sigma_ref", 1e3}});
    }
  }
  return j;
}

void SwaveOutput::write_plots() const {
  if (rows_.empty())
    return;
  const auto plots = dir_ / "plots";
  std::filesystem::create_directories(plots);
  const std::string vs = (dir_ / "vs.csv").string();
  const nlohmann::json s = summary();
  bool isotropic = false, shear = false;
  for (const Row& w : rows_)
    (w.info.during_shear ? shear : isotropic) = true;
  if (isotropic) {
    const auto script = plots / "vs_sigma.gp";
    write_atomically(script, [&](std::ostream& g) {
      g << "set datafile separator ','\nset terminal pngcairo size 900,600\nset grid\n"
        << "set logscale xy\nset xlabel 'mean stress p [kPa]'\nset ylabel 'Vs [m/s]'\n"
        << "set key left top\nset output '" << (plots / "vs_sigma.png").string() << "'\nplot ";
      bool first = true;
      for (const auto& f : s["fits"]) {
        if (f["method"] != "cross-correlation")
          continue;
        const std::string h = f["history"];
        const double cc = f["cement_content"];
        std::ostringstream sel;
        // Rows of this group: isotropic (column 3 = 0), same history and cement content.
        sel << "(strcol(4) eq '" << h << "' && $3 == 0 && abs($5 - " << cc
            << ") < 1e-9 ? $12 : 1/0)";
        g << (first ? "" : ", ") << "'" << vs << "' every ::1 using ($7/1000):" << sel.str()
          << " with points pt 7 ps 1.3 title '" << h << " " << 100 * cc << " %', "
          << f["alpha"].get<double>() << "*x**" << f["beta"].get<double>()
          << " with lines dt 2 title sprintf('%.1f (p/1 kPa)^{%.3f}', " << f["alpha"].get<double>()
          << ", " << f["beta"].get<double>() << ")";
        first = false;
      }
      if (first)
        g << "'" << vs << "' every ::1 using ($3 == 0 ? $7/1000 : 1/0):12 with points pt 7 "
          << "title 'Vs (cross-correlation)'";
      g << '\n';
    });
    run_gnuplot(script);
  }
  if (shear) {
    const auto script = plots / "vs_axial_strain.gp";
    write_atomically(script, [&](std::ostream& g) {
      g << "set datafile separator ','\nset terminal pngcairo size 900,600\nset grid\n"
        << "set xlabel 'axial strain [%]'\nset ylabel 'Vs [m/s]'\nset output '"
        << (plots / "vs_axial_strain.png").string() << "'\nplot '" << vs
        << "' every ::1 using ($3 == 1 ? 100*$10 : 1/0):12 with linespoints lw 2 pt 7 title "
           "'Vs (cross-correlation)', '' every ::1 using ($3 == 1 ? 100*$10 : 1/0):13 with "
           "linespoints lw 1 dt 2 pt 5 title 'start-to-start'\n";
    });
    run_gnuplot(script);
  }
}

} // namespace cemdem
