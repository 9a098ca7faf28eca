// The data files and the gnuplot script of a comparison report, and the call
// to gnuplot (failing soft: the report says when the plots are missing).

#include "apps/compare_plots.h"

#include "dem/atomic_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <numeric>

namespace cemdem {

namespace fs = std::filesystem;

namespace {

// A gnuplot single-quoted string.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s)
    out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

// A POSIX shell single-quoted word.
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s)
    out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

void write_curve(const fs::path& path, const ShearCurve& c) {
  write_atomically(path, [&](std::ostream& o) {
    o << std::setprecision(10)
      << "# axial_strain[%] volumetric_strain[%] q[kPa] bonds_broken_normal bonds_broken_shear\n";
    for (std::size_t k = 0; k < c.size(); ++k)
      o << 100 * c.axial_strain[k] << ' ' << 100 * c.volumetric_strain[k] << ' ' << c.q[k] / 1e3
        << ' ' << c.bonds_broken_normal[k] << ' ' << c.bonds_broken_shear[k] << '\n';
  });
}

// The mean radius of the profile at the start of shear (else the first one).
double initial_radius(const RunData& r) {
  const RadiusProfile* p = nullptr;
  if (!r.shear_snapshots.empty())
    p = r.profile(r.shear_snapshots.front().index);
  if (!p && !r.profiles.empty())
    p = &r.profiles.front();
  if (!p || p->r.empty())
    return 0;
  return std::accumulate(p->r.begin(), p->r.end(), 0.0) / static_cast<double>(p->r.size());
}

void write_profile(const fs::path& path, const RadiusProfile& p, double r0) {
  write_atomically(path, [&](std::ostream& o) {
    o << std::setprecision(10) << "# z[m] radius/initial_radius radius[m]\n";
    for (std::size_t k = 0; k < p.z.size(); ++k)
      o << p.z[k] << ' ' << p.r[k] / r0 << ' ' << p.r[k] << '\n';
  });
}

void write_points(const fs::path& path, const std::vector<std::array<double, 2>>& xz) {
  write_atomically(path, [&](std::ostream& o) {
    o << std::setprecision(10) << "# x[m] z[m]\n";
    for (const auto& p : xz)
      o << p[0] << ' ' << p[1] << '\n';
    if (xz.empty()) // gnuplot refuses an empty file: one point outside every plot
      o << "NaN NaN\n";
  });
}

// The boundary outline (±r, z) of a profile, for the breakage maps.
void write_outline(const fs::path& path, const RadiusProfile* p) {
  write_atomically(path, [&](std::ostream& o) {
    o << std::setprecision(10) << "# x[m] z[m]\n";
    if (!p) {
      o << "NaN NaN\n";
      return;
    }
    for (std::size_t k = 0; k < p->z.size(); ++k)
      o << p->r[k] << ' ' << p->z[k] << '\n';
    o << "\n\n";
    for (std::size_t k = 0; k < p->z.size(); ++k)
      o << -p->r[k] << ' ' << p->z[k] << '\n';
  });
}

} // namespace

std::string bond_map_file(std::size_t k) {
  return "bond_map_" + std::to_string(k + 1) + ".png";
}

bool has_bond_map(const StrainChoice& ch) {
  const auto any = [](const BondSlab& s) {
    return s.intact.size() + s.normal.size() + s.shear.size() > 0;
  };
  return (ch.slab_a && any(ch.bonds_a)) || (ch.slab_b && any(ch.bonds_b));
}

namespace {

// Stress, volume and breakage against axial strain, A and B on one figure each.
void plot_shear_curves(const Comparison& c, std::ostream& gp, PlotOutcome& r) {
  const std::string la = "A: " + c.a.name, lb = "B: " + c.b.name;
  gp << "set output 'q_axial_strain.png'\nset ylabel 'deviator stress q [kPa]'\n"
     << "plot 'data/a_shear.dat' using 1:3 with lines lw 2 title " << quoted(la)
     << ", 'data/b_shear.dat' using 1:3 with lines lw 2 title " << quoted(lb) << '\n';
  r.figures.push_back("q_axial_strain.png");
  gp << "set output 'volumetric_strain_axial_strain.png'\n"
     << "set ylabel 'volumetric strain [%] (contraction positive)'\n"
     << "plot 'data/a_shear.dat' using 1:2 with lines lw 2 title " << quoted(la)
     << ", 'data/b_shear.dat' using 1:2 with lines lw 2 title " << quoted(lb) << '\n';
  r.figures.push_back("volumetric_strain_axial_strain.png");
  if (c.a.cemented || c.b.cemented) {
    gp << "set output 'bonds_axial_strain.png'\nset ylabel 'broken bonds'\nplot ";
    const char* sep = "";
    for (const auto& [run, name, label] : {std::tuple{&c.a, "a", la}, std::tuple{&c.b, "b", lb}})
      if (run->cemented) {
        gp << sep << "'data/" << name << "_shear.dat' using 1:4 with lines lw 2 title "
           << quoted(label + ", normal") << ", '' using 1:5 with lines lw 2 dt 2 title "
           << quoted(label + ", shear");
        sep = ", ";
      }
    gp << '\n';
    r.figures.push_back("bonds_axial_strain.png");
  }
}

// Radius profiles: one colour per requested strain, A solid, B dashed.
void plot_radius_profiles(const Comparison& c, const fs::path& out, std::ostream& gp,
                          PlotOutcome& r) {
  const double r0a = initial_radius(c.a), r0b = initial_radius(c.b);
  std::vector<std::string> curves;
  for (std::size_t k = 0; k < c.choices.size(); ++k) {
    const StrainChoice& ch = c.choices[k];
    for (const auto& [has, run, snap, r0, name, dash] :
         {std::tuple{ch.has_a, &c.a, ch.snap_a, r0a, std::string("a"), 1},
          std::tuple{ch.has_b, &c.b, ch.snap_b, r0b, std::string("b"), 2}}) {
      const RadiusProfile* p = has ? run->profile(snap.index) : nullptr;
      if (!p || r0 <= 0)
        continue;
      const std::string file = "data/profile_" + name + "_" + std::to_string(k + 1) + ".dat";
      write_profile(out / file, *p, r0);
      std::ostringstream t;
      t << (name == "a" ? "A" : "B") << ", " << ch.request << " (" << std::fixed
        << std::setprecision(2) << 100 * snap.axial_strain << " %)";
      std::ostringstream s;
      s << quoted(file) << " using 2:1 with linespoints lw 2 lc " << k + 1 << " dt " << dash
        << " title " << quoted(t.str());
      curves.push_back(s.str());
    }
  }
  if (curves.empty())
    return;
  gp << "set output 'radius_profiles.png'\nset xlabel 'radius / radius at the start of shear'\n"
     << "set ylabel 'height above the bottom platen [m]'\nset key outside right\n"
     << "set yrange [0:*]\nplot ";
  for (std::size_t k = 0; k < curves.size(); ++k)
    gp << (k ? ", " : "") << curves[k];
  gp << "\nset key top left\nset autoscale y\n";
  r.figures.push_back("radius_profiles.png");
}

// The largest |x| and z [m] of the bonds and boundaries of both maps: their common axes.
std::array<double, 2> bond_map_extent(const Comparison& c, const StrainChoice& ch) {
  double x_max = 0, z_max = 0;
  for (const auto& [has, run, snap, slab] : {std::tuple{ch.slab_a, &c.a, ch.snap_a, &ch.bonds_a},
                                             std::tuple{ch.slab_b, &c.b, ch.snap_b, &ch.bonds_b}}) {
    if (!has)
      continue;
    for (const auto* v : {&slab->intact, &slab->normal, &slab->shear})
      for (const auto& p : *v) {
        x_max = std::max(x_max, std::abs(p[0]));
        z_max = std::max(z_max, p[1]);
      }
    if (const RadiusProfile* p = run->profile(snap.index))
      for (std::size_t i = 0; i < p->z.size(); ++i) {
        x_max = std::max(x_max, p->r[i]);
        z_max = std::max(z_max, p->z[i]);
      }
  }
  return {x_max, z_max};
}

// Breakage maps of requested strain k: A | B on the same axes.
void plot_bond_map(const Comparison& c, std::size_t k, const fs::path& out, std::ostream& gp) {
  const StrainChoice& ch = c.choices[k];
  const auto [x_max, z_max] = bond_map_extent(c, ch);
  gp << "set output " << quoted(bond_map_file(k)) << "\nset terminal pngcairo size 1200,560 "
     << "noenhanced\nset multiplot layout 1,2\nset size ratio -1\n"
     << "set key at screen 0.5,0.03 center horizontal\n"
     << "set xrange [" << -1.05 * x_max << ":" << 1.05 * x_max
     << "]\nset yrange [0:" << 1.05 * z_max << "]\n"
     << "set xlabel 'x [m]'\nset ylabel 'height above the bottom platen [m]'\n";
  for (const auto& [has, run, snap, slab, name] :
       {std::tuple{ch.slab_a, &c.a, ch.snap_a, &ch.bonds_a, std::string("a")},
        std::tuple{ch.slab_b, &c.b, ch.snap_b, &ch.bonds_b, std::string("b")}}) {
    const std::string stem = "data/bonds_" + name + "_" + std::to_string(k + 1);
    std::ostringstream title;
    title << (name == "a" ? "A: " : "B: ") << run->name << ", axial strain " << std::fixed
          << std::setprecision(2) << 100 * snap.axial_strain << " %";
    if (!has || slab->intact.size() + slab->normal.size() + slab->shear.size() == 0) {
      gp << "set title " << quoted(title.str() + " (no bonds)") << "\n"
         << "plot -1e30 notitle\n";
      continue;
    }
    write_points(out / (stem + "_intact.dat"), slab->intact);
    write_points(out / (stem + "_normal.dat"), slab->normal);
    write_points(out / (stem + "_shear.dat"), slab->shear);
    write_outline(out / (stem + "_outline.dat"), run->profile(snap.index));
    gp << "set title " << quoted(title.str()) << "\nplot " << quoted(stem + "_outline.dat")
       << " using 1:2 with lines lc 'black' title 'boundary', " << quoted(stem + "_intact.dat")
       << " using 1:2 with points pt 7 ps 0.3 lc 'gray70' title 'intact', "
       << quoted(stem + "_normal.dat")
       << " using 1:2 with points pt 7 ps 0.8 lc 'red' title 'broken in tension', "
       << quoted(stem + "_shear.dat")
       << " using 1:2 with points pt 5 ps 0.8 lc 'blue' title 'broken in shear'\n";
  }
  gp << "unset multiplot\nunset title\nset size noratio\nset autoscale\n"
     << "set terminal pngcairo size 900,600 noenhanced\nset key default\nset key top left\n"
     << "set xlabel 'axial strain [%]'\n";
}

// Runs compare.gp in `out` when gnuplot is there; notes in r what is missing.
void run_gnuplot(const fs::path& out, PlotOutcome& r) {
  for (const std::string& f : r.figures)
    fs::remove(out / f); // a figure left by an earlier report must not pass for this one
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    r.note = "gnuplot not found: the figures are not drawn; `gnuplot compare.gp` in this "
             "directory draws them.";
    return;
  }
  const std::string cmd =
      "cd " + shell_quoted(out.string()) + " && gnuplot compare.gp > " + "gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0)
    r.note = "gnuplot failed (see gnuplot.log): some figures may be missing; `gnuplot "
             "compare.gp` in this directory draws them.";
  for (const std::string& f : r.figures)
    r.drawn[f] = fs::exists(out / f);
}

} // namespace

PlotOutcome draw_plots(const Comparison& c, const fs::path& out) {
  PlotOutcome r;
  const fs::path data = out / "data";
  fs::create_directories(data);
  write_curve(data / "a_shear.dat", c.a.shear);
  write_curve(data / "b_shear.dat", c.b.shear);

  std::ostringstream gp;
  gp << "# Draws the comparison's figures: gnuplot compare.gp (in this directory)\n"
     << "set terminal pngcairo size 900,600 noenhanced\nset grid\nset key top left\n"
     << "set xlabel 'axial strain [%]'\n";
  plot_shear_curves(c, gp, r);
  plot_radius_profiles(c, out, gp, r);
  for (std::size_t k = 0; k < c.choices.size(); ++k)
    if (has_bond_map(c.choices[k])) {
      plot_bond_map(c, k, out, gp);
      r.figures.push_back(bond_map_file(k));
    }
  write_atomically(out / "compare.gp", [&](std::ostream& o) { o << gp.str(); });
  run_gnuplot(out, r);
  return r;
}

} // namespace cemdem
