#pragma once
// Shear curves of a triaxial run's history.csv and of the stored references
// (cases/reference/*.csv), sampled every 0.25 % of axial strain, for the
// regression tests.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cemdem::testing {

struct Curve {
  std::vector<double> ea, q, ev;
  std::vector<double> sr; // radial stress [Pa] (runs only, not in the references)
};

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ','))
    f.push_back(x);
  return f;
}

// The rows of stage `shear_stage` of history.csv, linearly interpolated at
// 0.25 %, 0.5 %, ... up to `max_strain`.
inline Curve sample(const std::filesystem::path& history, int shear_stage,
                    double max_strain = 0.1) {
  std::ifstream in(history);
  std::string line;
  std::getline(in, line);
  const auto head = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < head.size(); ++k)
    col[head[k]] = k;
  std::vector<double> ea, q, ev, sr;
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (std::stoi(f[col["stage"]]) != shear_stage)
      continue;
    ea.push_back(std::stod(f[col["axial_strain"]]));
    q.push_back(std::stod(f[col["q"]]));
    ev.push_back(std::stod(f[col["volumetric_strain"]]));
    sr.push_back(std::stod(f[col["sigma_radial"]]));
  }
  Curve c;
  for (int i = 1; 0.0025 * i <= max_strain + 1e-12; ++i) {
    const double e = 0.0025 * i;
    for (std::size_t k = 1; k < ea.size(); ++k)
      if (ea[k] >= e) {
        const double t = (e - ea[k - 1]) / (ea[k] - ea[k - 1]);
        c.ea.push_back(e);
        c.q.push_back(q[k - 1] + t * (q[k] - q[k - 1]));
        c.ev.push_back(ev[k - 1] + t * (ev[k] - ev[k - 1]));
        c.sr.push_back(sr[k - 1] + t * (sr[k] - sr[k - 1]));
        break;
      }
  }
  return c;
}

// A stored reference curve (axial_strain, q, volumetric_strain per row).
inline Curve read_reference(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  Curve c;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'a')
      continue;
    const auto f = split(line);
    c.ea.push_back(std::stod(f[0]));
    c.q.push_back(std::stod(f[1]));
    c.ev.push_back(std::stod(f[2]));
  }
  return c;
}

} // namespace cemdem::testing
