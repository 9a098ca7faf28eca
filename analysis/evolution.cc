#include "analysis/evolution.h"

#include "dem/gnuplot.h"
#include "dem/atomic_file.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>

namespace cemdem::analysis {

namespace {

// Empty for an unknown value, so that CSV readers and gnuplot see a gap.
struct Maybe {
  double v;
};
std::ostream& operator<<(std::ostream& o, Maybe m) {
  if (std::isfinite(m.v))
    o << m.v;
  return o;
}

std::string csv_quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + '"';
}

std::string strain_cell(double e) {
  if (!std::isfinite(e))
    return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << 100.0 * e << " %";
  return o.str();
}

// Four significant digits, without an exponent below 1e6.
std::string force_cell(double v) {
  std::ostringstream o;
  const double a = std::abs(v);
  if (a >= 1000 && a < 1e6)
    o << std::fixed << std::setprecision(0) << v;
  else
    o << std::setprecision(4) << v;
  return o.str();
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

} // namespace

bool write_evolution(const std::filesystem::path& out, const std::vector<SnapshotSummary>& rows) {
  const char* tensors[] = {"R", "Fn", "Fs"};
  write_atomically(out / "evolution.csv", [&](std::ostream& o) {
    o << std::setprecision(std::numeric_limits<double>::max_digits10)
      << "index,snapshot,stage_type,axial_strain,particles,contacts,coordination";
    for (const char* t : tensors)
      o << ',' << t << "_lambda_x," << t << "_lambda_y," << t << "_lambda_z," << t << "_y_over_x,"
        << t << "_z_over_x," << t << "_z_over_y," << t << "_anisotropy";
    o << ",fn_mean,fn_max,fn_std,fn_cov,mesoscale_void_ratio,mesoscale_coordination,"
         "mesoscale_spheres,bonds,broken_normal,broken_shear,broken_normal_fraction,"
         "broken_shear_fraction,bonded_gaps,label\n";
    for (const SnapshotSummary& r : rows) {
      const auto st = r.info.attributes.find("stage_type");
      o << r.info.index << ',' << r.info.name << ','
        << (st != r.info.attributes.end() && st->is_string() ? st->get<std::string>() : "") << ','
        << Maybe{r.axial_strain} << ',' << r.particles << ',' << r.contacts << ','
        << r.coordination;
      for (const Fabric* f : {&r.orientation, &r.normal_force, &r.shear_force})
        o << ',' << f->lambda_x << ',' << f->lambda_y << ',' << f->lambda_z << ','
          << Maybe{f->y_over_x()} << ',' << Maybe{f->z_over_x()} << ',' << Maybe{f->z_over_y()}
          << ',' << f->anisotropy;
      o << ',' << r.force.mean << ',' << r.force.max << ',' << r.force.std_dev << ','
        << r.force.cov() << ',' << Maybe{r.mesoscale_spheres ? r.mesoscale_void_ratio : NAN} << ','
        << Maybe{r.mesoscale_spheres ? r.mesoscale_coordination : NAN} << ',' << r.mesoscale_spheres
        << ',' << r.bonds << ',' << r.broken_normal << ',' << r.broken_shear << ','
        << r.broken_fraction(r.broken_normal) << ',' << r.broken_fraction(r.broken_shear) << ','
        << csv_quoted(r.info.label) << '\n';
    }
  });

  write_atomically(out / "summary.md", [&](std::ostream& o) {
    o << "# Microscale analysis\n\n"
      << "Axial strain from the start of shear. Eigenvalues attributed to the axis their "
         "eigenvector is closest to (z: loading axis). R: contact orientation, "
         "F^n: normal force, F^s: shear force fabric (paper Eqs. 1-2), over the touching "
         "pairs and the intact bonds across a gap (PFC's contacts).\n\n"
      << "## Eigenvalue ratios (paper Table 4)\n\n"
      << "| snapshot | axial strain | tensor | λy/λx | λz/λx | λz/λy | anisotropy |\n"
      << "|---|---|---|---|---|---|---|\n";
    const char* names[] = {"R", "F^n", "F^s"};
    for (const SnapshotSummary& r : rows) {
      const Fabric* f[] = {&r.orientation, &r.normal_force, &r.shear_force};
      for (int t = 0; t < 3; ++t)
        o << "| " << r.info.name << " | " << strain_cell(r.axial_strain) << " | " << names[t]
          << " | " << fixed(f[t]->y_over_x(), 2) << " | " << fixed(f[t]->z_over_x(), 2) << " | "
          << fixed(f[t]->z_over_y(), 2) << " | " << fixed(f[t]->anisotropy, 3) << " |\n";
    }
    o << "\n## Normal contact force (paper Table 3)\n\n"
      << "| snapshot | axial strain | contacts (bonded gaps) | mean [N] | max [N] | CoV | "
         "coordination |\n"
      << "|---|---|---|---|---|---|---|\n";
    for (const SnapshotSummary& r : rows)
      o << "| " << r.info.name << " | " << strain_cell(r.axial_strain) << " | " << r.contacts
        << " (" << r.bonded_gaps << ")"
        << " | " << force_cell(r.force.mean) << " | " << force_cell(r.force.max) << " | "
        << fixed(r.force.cov(), 3) << " | " << fixed(r.coordination, 3) << " |\n";
    o << "\n## Mesoscale averages (paper Fig. 16) and broken bonds (Fig. 14)\n\n"
      << "| snapshot | axial strain | void ratio | coordination | bonds | broken normal | "
         "broken shear |\n|---|---|---|---|---|---|---|\n";
    for (const SnapshotSummary& r : rows)
      o << "| " << r.info.name << " | " << strain_cell(r.axial_strain) << " | "
        << (r.mesoscale_spheres ? fixed(r.mesoscale_void_ratio, 4) : "-") << " | "
        << (r.mesoscale_spheres ? fixed(r.mesoscale_coordination, 3) : "-") << " | " << r.bonds
        << " | " << (r.bonds ? fixed(100 * r.broken_fraction(r.broken_normal), 2) + " %" : "-")
        << " | " << (r.bonds ? fixed(100 * r.broken_fraction(r.broken_shear), 2) + " %" : "-")
        << " |\n";
    o << "\nSnapshot labels:\n\n";
    for (const SnapshotSummary& r : rows)
      o << "- " << r.info.name << ": " << r.info.label << '\n';
  });

  // Evolution figures, against the axial strain (columns of evolution.csv).
  const auto ratios = out / "eigenvalue_ratios.png", aniso = out / "anisotropy.png",
             bonds = out / "broken_bonds.png", meso = out / "mesoscale.png",
             force = out / "normal_force.png";
  const auto csv = quoted(out / "evolution.csv");
  return run_gnuplot(out / "plots.gp", {ratios, aniso, bonds, meso, force}, [&](std::ostream& o) {
    o << "set terminal pngcairo size 900,600\nset datafile separator ','\nset grid\n"
      << "set key autotitle columnhead\nset xlabel 'axial strain [%]'\nset style data linespoints\n"
      << png_output(ratios) << "set ylabel 'λz/λx'\nset title 'Eigenvalue ratios (Fig. 19)'\n"
      << "plot " << csv << " using (100*$4):12 title 'R', '' using (100*$4):19 title 'F^n', "
      << "'' using (100*$4):26 title 'F^s'\n"
      << png_output(aniso) << "set ylabel 'deviatoric anisotropy [-]'\nset title ''\n"
      << "plot " << csv << " using (100*$4):14 title 'R', '' using (100*$4):21 title 'F^n', "
      << "'' using (100*$4):28 title 'F^s'\n"
      << png_output(bonds) << "set ylabel 'broken bonds [%]'\nset title 'Broken bonds (Fig. 14)'\n"
      << "plot " << csv << " using (100*$4):(100*$39) title 'normal', '' using "
      << "(100*$4):(100*$40) title 'shear', '' using (100*$4):(100*($39+$40)) title 'total'\n"
      << png_output(meso) << "set title 'Mesoscale averages (Fig. 16)'\n"
      << "set ylabel 'void ratio'\nset y2label 'coordination number'\nset y2tics\nset ytics "
         "nomirror\n"
      << "plot " << csv << " using (100*$4):33 axes x1y1 title 'void ratio', '' using "
      << "(100*$4):34 axes x1y2 title 'coordination'\n"
      << "unset y2label\nunset y2tics\nset ytics mirror\n"
      << png_output(force) << "set title 'Normal contact force (Table 3)'\n"
      << "set ylabel 'force [N]'\nset y2label 'CoV [-]'\nset y2tics\nset ytics nomirror\n"
      << "plot " << csv << " using (100*$4):29 axes x1y1 title 'mean', '' using (100*$4):30 axes "
      << "x1y1 title 'max', '' using (100*$4):32 axes x1y2 title 'CoV'\n";
  });
}

void write_wave_field_index(const std::filesystem::path& out,
                            const std::vector<WaveFieldRow>& rows) {
  std::filesystem::create_directories(out / "wave_field");
  write_atomically(out / "wave_field" / "index.csv", [&](std::ostream& o) {
    o << std::setprecision(std::numeric_limits<double>::max_digits10)
      << "probe,time,snapshot,reference,grains,max_abs_shear_strain,rms_shear_strain,label\n";
    for (const WaveFieldRow& r : rows)
      o << r.probe.id << ',' << r.probe.time << ',' << r.snapshot << ',' << r.probe.reference << ','
        << r.field.grains << ',' << r.field.max_abs_shear << ',' << r.field.rms_shear << ','
        << csv_quoted(r.label) << '\n';
  });
}

} // namespace cemdem::analysis
