#pragma once
// The PNG figures of one snapshot (gnuplot scripts beside them): spherical
// histograms (Figs. 17-18), the normal-force histogram with its normal fit
// (Fig. 11), force chains (Figs. 8, 13), porosity and coordination maps
// (Figs. 9-10, 13), the breakage map (Fig. 15).

#include "analysis/force_statistics.h"
#include "analysis/specimen_geometry.h"
#include "analysis/spherical_histogram.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::analysis {

struct ChainSegment {
  Vec3 a, b;           // the two centres
  double normal_force; // [N]
};

struct BreakagePoint {
  Vec3 position;
  bool shear; // false: broken in tension (normal mode)
};

struct SnapshotPlotData {
  std::string label;
  SpecimenGeometry geometry;
  SphericalHistogram histogram;
  ForceHistogram force_histogram;
  ForceStatistics force;
  std::vector<ChainSegment> chains;
  std::size_t map_spheres = 0; // local_map.csv rows
  bool map_is_grid = false;    // at least 2 x 2 of them (else drawn as points)
  bool has_bonds = false;
  std::vector<BreakagePoint> broken;
};

// Draws DIR/*.png from `d` and DIR/local_map.csv, DIR/force_histogram.csv.
// False when gnuplot is absent or failed.
bool draw_snapshot_plots(const std::filesystem::path& dir, const SnapshotPlotData& d);

} // namespace cemdem::analysis
