#include "analysis/analyze.h"

#include "analysis/bond_events.h"
#include "analysis/evolution.h"
#include "analysis/wave_field.h"
#include "dem/error.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace cemdem::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string percent(double e) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << 100.0 * e << " %";
  return o.str();
}

std::string attribute_string(const SnapshotInfo& s, const char* key) {
  const auto it = s.attributes.find(key);
  return it != s.attributes.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// Axial strain from the start of shear of each snapshot (NaN: none). The
// triaxial output zeroes its strain gauges when the first shear starts, so
// the snapshot just before the first shear snapshot (the consolidated,
// possibly cemented, specimen) is at 0; the shear snapshots carry theirs.
// Runs without a shear stage: the snapshots' own axial_strain.
std::vector<double> shear_strains(const std::vector<SnapshotInfo>& list,
                                  const std::vector<bool>& is_probe) {
  std::vector<double> e(list.size(), nan);
  auto strain_of = [&](std::size_t k) {
    const auto it = list[k].attributes.find("axial_strain");
    return it != list[k].attributes.end() && it->is_number() ? it->get<double>() : nan;
  };
  std::size_t first = list.size();
  for (std::size_t k = 0; k < list.size(); ++k)
    if (!is_probe[k] && attribute_string(list[k], "stage_type") == "shear") {
      first = k;
      break;
    }
  if (first == list.size()) {
    for (std::size_t k = 0; k < list.size(); ++k)
      if (!is_probe[k])
        e[k] = strain_of(k);
    return e;
  }
  for (std::size_t k = first; k-- > 0;)
    if (!is_probe[k]) {
      e[k] = 0.0;
      break;
    }
  for (std::size_t k = first; k < list.size(); ++k)
    if (!is_probe[k] && attribute_string(list[k], "stage_type") == "shear")
      e[k] = strain_of(k);
  return e;
}

} // namespace

std::vector<double> parse_strain_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    const std::string t = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    const bool pct = !t.empty() && t.back() == '%';
    const std::string num = pct ? t.substr(0, t.size() - 1) : t;
    double v = 0;
    const auto [end, ec] = std::from_chars(num.data(), num.data() + num.size(), v);
    if (num.empty() || ec != std::errc() || end != num.data() + num.size() || !std::isfinite(v))
      throw Error("--at-strain: '" + t + "' is not an axial strain (write 0.01 or 1%)");
    out.push_back(pct ? v / 100.0 : v);
  }
  if (out.empty())
    throw Error("--at-strain: no strain given in '" + text + "'");
  return out;
}

void analyze(const AnalyzeOptions& options, std::ostream& log) {
  namespace fs = std::filesystem;
  // Everything is checked before the first file is written.
  if (!fs::is_directory(options.dir))
    throw Error(options.dir.string() + ": no such run directory");
  fs::path file = options.dir / "snapshots.h5";
  if (!fs::exists(file)) {
    if (!fs::exists(file.string() + ".part"))
      throw Error(file.string() + ": not found (cemdem analyze needs the output directory of a "
                                  "run that wrote snapshots)");
    file = file.string() + ".part";
    log << "cemdem: note: the run did not finish; analysing the snapshots it wrote in "
        << file.string() << '\n';
  }
  const std::vector<SnapshotInfo> list = list_snapshots(file);
  if (list.empty())
    throw Error(file.string() + ": holds no snapshot");
  std::vector<bool> is_probe(list.size());
  std::vector<std::optional<ProbeInfo>> probes(list.size());
  std::map<std::size_t, std::size_t> row_of_index;
  for (std::size_t k = 0; k < list.size(); ++k)
    row_of_index[list[k].index] = k;
  for (std::size_t k = 0; k < list.size(); ++k) {
    probes[k] = probe_info(list[k]);
    is_probe[k] = probes[k].has_value();
    if (probes[k] && !row_of_index.contains(probes[k]->reference))
      throw Error(file.string() + ": probe snapshot " + list[k].name + " refers to snapshot " +
                  std::to_string(probes[k]->reference) + ", which is not in the file");
  }
  const std::vector<double> strain = shear_strains(list, is_probe);
  fs::path events_file = options.dir / "bond_events.csv";
  if (!fs::exists(events_file))
    events_file = events_file.string() + ".part";
  const bool have_events = fs::exists(events_file);
  const std::vector<BondEvent> events =
      have_events ? read_bond_events(events_file) : std::vector<BondEvent>{};

  std::set<std::size_t> chosen; // rows of list
  std::vector<std::string> choices;
  if (options.at_strain.empty()) {
    for (std::size_t k = 0; k < list.size(); ++k)
      if (!is_probe[k])
        chosen.insert(k);
  } else {
    for (double want : options.at_strain) {
      std::size_t best = list.size();
      for (std::size_t k = 0; k < list.size(); ++k)
        if (std::isfinite(strain[k]) &&
            (best == list.size() || std::abs(strain[k] - want) < std::abs(strain[best] - want)))
          best = k;
      if (best == list.size())
        throw Error(file.string() + ": no snapshot has an axial strain, so --at-strain cannot "
                                    "choose; leave it out to analyse every snapshot");
      chosen.insert(best);
      choices.push_back("cemdem: axial strain " + percent(want) + ": snapshot " + list[best].name +
                        " (\"" + list[best].label + "\", axial strain " + percent(strain[best]) +
                        ")");
    }
  }

  const fs::path out = options.output.empty() ? options.dir / "analysis" : options.output;
  fs::create_directories(out);
  for (const std::string& c : choices)
    log << c << '\n';
  bool plots = true;
  std::vector<SnapshotSummary> rows;
  for (std::size_t k : chosen) {
    const Snapshot s = read_snapshot(file, list[k].index);
    log << "cemdem: snapshot " << list[k].name << " (" << list[k].label << ")\n";
    const SnapshotOutput r =
        analyse_snapshot(s, strain[k], options.settings, out / ("snapshot_" + list[k].name));
    plots = plots && r.plots_drawn;
    rows.push_back(r.summary);
  }
  plots = write_evolution(out, rows) && plots;
  if (have_events) {
    // Every bond is in the bonds/ group of every snapshot after installation.
    std::size_t bonds = 0;
    for (const SnapshotSummary& r : rows)
      bonds = std::max(bonds, r.bonds);
    if (bonds == 0)
      for (std::size_t k = list.size(); k-- > 0;)
        if (!is_probe[k]) {
          bonds = read_snapshot(file, list[k].index).bonds.size();
          break;
        }
    plots = write_breakage_history(out, events, bonds) && plots;
  }

  std::vector<WaveFieldRow> waves;
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (!probes[k])
      continue;
    const ProbeInfo& p = *probes[k];
    const Snapshot ref = read_snapshot(file, p.reference);
    const Snapshot now = read_snapshot(file, list[k].index);
    const double d50 = specimen_geometry(ref.particles).d50;
    const fs::path dir =
        out / "wave_field" / ("probe_" + std::to_string(p.id)) / ("snapshot_" + list[k].name);
    const WaveFieldSummary w = write_wave_field(ref, now, options.settings.gradient_radius * d50,
                                                options.settings.slab_thickness * d50, dir);
    plots = plots && w.plots_drawn;
    waves.push_back({p, list[k].name, list[k].label, w});
  }
  if (waves.empty())
    log << "cemdem: the run recorded no shear-wave probe: no wave field\n";
  else
    write_wave_field_index(out, waves);
  if (!plots)
    log << "cemdem: note: some PNGs not drawn (gnuplot missing or failed); the scripts "
           "(plots.gp) are beside the data\n";
  log << "cemdem: analysis of " << rows.size() << " snapshot" << (rows.size() == 1 ? "" : "s")
      << (waves.empty() ? std::string()
                        : " and " + std::to_string(waves.size()) + " probe snapshots")
      << " in " << out.string() << '\n';
}

} // namespace cemdem::analysis
