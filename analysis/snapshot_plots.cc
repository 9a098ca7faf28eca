#include "analysis/snapshot_plots.h"

#include "dem/gnuplot.h"

#include <algorithm>
#include <array>
#include <iomanip>
#include <ostream>
#include <string>

namespace cemdem::analysis {

namespace {

// A closed surface through the bin centres, radius value / (1/bins), with a
// row at each pole (the mean of the polar band) so that it has no hole.
void rose_block(std::ostream& o, const char* name, const SphericalBins& bins,
                const std::vector<double>& v) {
  const double iso = 1.0 / static_cast<double>(bins.size());
  o << '$' << name << " << EOD\n";
  auto mean_band = [&](std::size_t band) {
    double m = 0;
    for (std::size_t s = 0; s < bins.sectors; ++s)
      m += v[band * bins.sectors + s];
    return m / static_cast<double>(bins.sectors) / iso;
  };
  auto row = [&](double c, auto radius) {
    for (std::size_t s = 0; s <= bins.sectors; ++s) {
      const std::size_t sector = s % bins.sectors;
      const double r = radius(sector);
      const Vec3 p =
          r * SphericalBins::direction(c, 0.5 * (bins.phi_lo(sector) + bins.phi_hi(sector)));
      o << p.x << ' ' << p.y << ' ' << p.z << ' ' << r << '\n';
    }
    o << '\n';
  };
  const double south = mean_band(0), north = mean_band(bins.bands - 1);
  row(-1.0, [&](std::size_t) { return south; });
  for (std::size_t band = 0; band < bins.bands; ++band)
    row(0.5 * (bins.cos_lo(band) + bins.cos_hi(band)),
        [&](std::size_t sector) { return v[band * bins.sectors + sector] / iso; });
  row(1.0, [&](std::size_t) { return north; });
  o << "EOD\n";
}

// Spherical histograms: radius 1 is the isotropic distribution.
void script_roses(std::ostream& o, const SnapshotPlotData& d, const std::filesystem::path& png) {
  rose_block(o, "orientation", d.histogram.bins, d.histogram.orientation);
  rose_block(o, "normal", d.histogram.bins, d.histogram.normal_force);
  rose_block(o, "shear", d.histogram.bins, d.histogram.shear_force);
  o << "set terminal pngcairo size 1500,520\n"
    << png_output(png) << "set multiplot layout 1,3 title '" << d.label
    << " (radius 1: isotropic)'\n"
    << "set view equal xyz\nset view 75,30\nset xyplane at 0\nunset key\nunset colorbox\n"
    << "set pm3d depthorder border lc rgb '#404040' lw 0.3\nset palette rgb 33,13,10\n"
    << "set xlabel 'x'\nset ylabel 'y'\nset zlabel 'z'\n"
    << "set title 'contact orientation'\nsplot $orientation using 1:2:3:4 with pm3d\n"
    << "set title 'normal force'\nsplot $normal using 1:2:3:4 with pm3d\n"
    << "set title 'shear force'\nsplot $shear using 1:2:3:4 with pm3d\n"
    << "unset multiplot\nreset\n";
}

// Normal-force histogram and the normal distribution of the same mean and sd.
void script_force_histogram(std::ostream& o, const SnapshotPlotData& d,
                            const std::filesystem::path& dir, const std::filesystem::path& png) {
  o << "set terminal pngcairo size 900,600\nset datafile separator ','\nset grid\n"
    << png_output(png) << "set title '" << d.label << ": mean " << d.force.mean << " N, sd "
    << d.force.std_dev << " N, max " << d.force.max << " N'\n"
    << "set xlabel 'normal contact force [N]'\nset ylabel 'contacts'\n"
    << "set style fill solid 0.5\n"
    << "plot " << quoted(dir / "force_histogram.csv")
    << " skip 1 using (($1+$2)/2):3:($2-$1) with boxes title 'contacts', '' skip 1 using "
       "(($1+$2)/2):4 with lines lw 2 title 'normal distribution'\n"
    << "reset\nset datafile separator ','\n";
}

// Force chains: five classes of f_n / <f_n>, wider and darker with force.
void script_force_chains(std::ostream& o, const SnapshotPlotData& d, const std::string& xz_terminal,
                         const std::filesystem::path& png) {
  const std::array<double, 5> upper{0.5, 1.0, 2.0, 3.0, 1e300};
  const std::array<double, 5> width{0.3, 0.8, 1.6, 2.6, 3.6};
  const std::array<const char*, 5> colour{"#c0c0c0", "#8080ff", "#2040c0", "#c03020", "#600000"};
  o << "$chains << EOD\n";
  for (std::size_t k = 0; k < upper.size(); ++k) {
    const double lo = k ? upper[k - 1] : -1e300;
    o << "0 0 0 0\n"; // every block non-empty
    for (const ChainSegment& s : d.chains) {
      const double r = d.force.mean != 0 ? s.normal_force / d.force.mean : 0.0;
      if (r >= lo && r < upper[k])
        o << s.a.x << ' ' << s.a.z << ' ' << s.b.x - s.a.x << ' ' << s.b.z - s.a.z << '\n';
    }
    o << "\n\n";
  }
  o << "EOD\nset datafile separator whitespace\n"
    << xz_terminal << png_output(png) << "set title '" << d.label
    << ": normal forces on the central xz-slab'\nset size ratio -1\n"
    << "set xlabel 'x [m]'\nset ylabel 'z [m]'\nset key outside bottom center horizontal\n"
    << "plot ";
  const std::array<const char*, 5> names{"< 0.5", "0.5-1", "1-2", "2-3", "> 3"};
  for (std::size_t k = 0; k < upper.size(); ++k)
    o << (k ? ", " : "") << "$chains index " << k
      << " every ::1 using 1:2:3:4 with vectors nohead lw " << width[k] << " lc rgb '" << colour[k]
      << "' title 'f_n/<f_n> " << names[k] << "'";
  o << "\nreset\n";
}

// Local maps from the grid of measurement spheres.
void script_local_maps(std::ostream& o, const SnapshotPlotData& d, const std::filesystem::path& dir,
                       const std::string& xz_terminal, const std::filesystem::path& porosity,
                       const std::filesystem::path& coordination) {
  const SpecimenGeometry& g = d.geometry;
  const auto csv = quoted(dir / "local_map.csv");
  const char* style = d.map_is_grid ? "pm3d" : "points pt 7 ps 2 palette";
  o << xz_terminal << "set datafile separator ','\n"
    << "set view map\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'z [m]'\n"
    << "set palette rgb 33,13,10\nset pm3d map interpolate 2,2\nunset key\n"
    << "set xrange [" << g.centre.x - g.radius << ':' << g.centre.x + g.radius << "]\n"
    << "set yrange [" << g.z_min << ':' << g.z_max << "]\n";
  o << png_output(porosity) << "set title '" << d.label << ": porosity'\n"
    << "splot " << csv << " skip 1 using 1:2:3 with " << style << "\n";
  o << png_output(coordination) << "set title '" << d.label << ": coordination number'\n"
    << "splot " << csv << " skip 1 using 1:2:5 with " << style << "\nreset\n";
}

void script_breakage(std::ostream& o, const SnapshotPlotData& d, const std::string& xz_terminal,
                     const std::filesystem::path& png) {
  const SpecimenGeometry& g = d.geometry;
  o << "$broken << EOD\n";
  for (int shear = 0; shear < 2; ++shear) {
    o << g.centre.x << ' ' << 1e300 << '\n'; // every block non-empty, off the plot
    for (const BreakagePoint& b : d.broken)
      if (b.shear == (shear == 1))
        o << b.position.x << ' ' << b.position.z << '\n';
    o << "\n\n";
  }
  o << "EOD\n"
    << xz_terminal << png_output(png) << "set title '" << d.label
    << ": broken bonds on the central xz-slab'\n"
    << "set size ratio -1\nset xlabel 'x [m]'\nset ylabel 'z [m]'\n"
    << "set key outside bottom center horizontal\n"
    << "set xrange [" << g.centre.x - g.radius << ':' << g.centre.x + g.radius << "]\n"
    << "set yrange [" << g.z_min << ':' << g.z_max << "]\n"
    << "plot $broken index 0 with points pt 7 ps 0.4 lc rgb '#2040c0' title 'normal', "
       "$broken index 1 with points pt 6 ps 1.2 lc rgb '#c03020' title 'shear'\nreset\n";
}

} // namespace

bool draw_snapshot_plots(const std::filesystem::path& dir, const SnapshotPlotData& d) {
  const auto roses = dir / "spherical_histograms.png", forces = dir / "force_histogram.png",
             chains = dir / "force_chains.png", porosity = dir / "porosity_map.png",
             coordination = dir / "coordination_map.png", breakage = dir / "breakage_map.png";
  std::vector<std::filesystem::path> pngs{roses, forces, chains};
  if (d.map_spheres > 0)
    pngs.insert(pngs.end(), {porosity, coordination});
  if (d.has_bonds)
    pngs.push_back(breakage);
  const SpecimenGeometry& g = d.geometry;
  // Canvas of the specimen's xz aspect ratio, with room for titles and keys.
  const int w = 800;
  const int hgt = static_cast<int>(w * g.height() / std::max(2 * g.radius, 1e-300)) + 160;
  const std::string xz_terminal = "set terminal pngcairo size " + std::to_string(w) + "," +
                                  std::to_string(std::clamp(hgt, 300, 2400)) + "\n";
  return run_gnuplot(dir / "plots.gp", pngs, [&](std::ostream& o) {
    o << std::setprecision(8);
    o << "# " << d.label << "\nset encoding utf8\n";
    script_roses(o, d, roses);
    script_force_histogram(o, d, dir, forces);
    script_force_chains(o, d, xz_terminal, chains);
    if (d.map_spheres > 0)
      script_local_maps(o, d, dir, xz_terminal, porosity, coordination);
    if (d.has_bonds)
      script_breakage(o, d, xz_terminal, breakage);
  });
}

} // namespace cemdem::analysis
