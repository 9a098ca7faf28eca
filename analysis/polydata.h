#pragma once
// ParaView PolyData (.vtp, ASCII XML) of points, lines and polygons with
// named scalar or 3-vector data on points or cells: the analysis's glyphs,
// force chains and breakage maps. Written atomically.

#include "dem/vec3.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::analysis {

struct DataArray {
  std::string name;
  int components = 1;         // 1 or 3
  std::vector<double> values; // components per tuple
};

struct PolyData {
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> verts, lines, polys; // point indices per cell
  std::vector<DataArray> point_data;
  std::vector<DataArray> cell_data; // cells in the order verts, lines, polys
};

void write_vtp(const std::filesystem::path& path, const PolyData& d);

} // namespace cemdem::analysis
