#include "dem/vtk_output.h"

#include "dem/atomic_file.h"

#include <cstdint>
#include <cstring>
#include <iomanip>

namespace cemdem {

namespace {

void base64(std::string& out, const unsigned char* d, std::size_t n) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < n) {
    std::uint32_t v = d[i] << 16;
    if (i + 1 < n)
      v |= d[i + 1] << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < n ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
}

// One data array of a .vtu, binary, appended to `out`.
template <typename T>
void append(std::string& out, const PvtuArray& head, const std::vector<T>& data) {
  out += "<DataArray type=\"";
  out += head.type;
  out += "\" Name=\"";
  out += head.name;
  out += "\" NumberOfComponents=\"" + std::to_string(head.components) + "\" format=\"binary\">\n";
  append_vtk_binary(out, data.data(), data.size() * sizeof(T));
  out += "\n</DataArray>\n";
}

template <typename T, typename F>
std::vector<T> column(const std::vector<std::uint32_t>& rows, F&& value) {
  std::vector<T> out;
  out.reserve(rows.size());
  for (std::uint32_t k : rows)
    out.push_back(static_cast<T>(value(k)));
  return out;
}

std::vector<double> flatten(const std::vector<Vec3>& v, const std::vector<std::uint32_t>& rows) {
  std::vector<double> out;
  out.reserve(3 * rows.size());
  for (std::uint32_t k : rows) {
    out.push_back(v[k].x);
    out.push_back(v[k].y);
    out.push_back(v[k].z);
  }
  return out;
}

// The point data of a particle .vtu, in the order append_point_data()
// writes them; the .pvtu lists them too.
const std::vector<PvtuArray> point_arrays = {
    {"Float64", "radius", 1},           {"Int64", "id", 1},
    {"Int32", "material", 1},           {"Float64", "velocity", 3},
    {"Float64", "angular_velocity", 3}, {"Float64", "force", 3}};

// The point data of the rows `rows` of `p`, one array at a time (a
// snapshot's string holds every array once, no copy of them beside).
void append_point_data(std::string& out, const Particles& p,
                       const std::vector<std::uint32_t>& rows) {
  const std::vector<PvtuArray>& a = point_arrays;
  append(out, a[0], column<double>(rows, [&](auto k) { return p.radius[k]; }));
  append(out, a[1], column<std::int64_t>(rows, [&](auto k) { return p.id[k]; }));
  append(out, a[2], column<std::int32_t>(rows, [&](auto k) { return p.material[k]; }));
  append(out, a[3], flatten(p.v, rows));
  append(out, a[4], flatten(p.w, rows));
  append(out, a[5], flatten(p.f, rows));
}

} // namespace

void append_vtk_binary(std::string& out, const void* data, std::size_t bytes) {
  // VTK's inline binary: the UInt32 byte count and the data, encoded together.
  std::string raw(sizeof(std::uint32_t) + bytes, '\0');
  const auto len = static_cast<std::uint32_t>(bytes);
  std::memcpy(raw.data(), &len, sizeof len);
  if (bytes)
    std::memcpy(raw.data() + sizeof len, data, bytes);
  base64(out, reinterpret_cast<const unsigned char*>(raw.data()), raw.size());
}

VtkSeries::VtkSeries(std::filesystem::path dir, std::string name)
    : dir_(std::move(dir)), name_(std::move(name)) {
  std::filesystem::create_directories(dir_);
  pvd_ = dir_ / (name_ + ".pvd");
}

void write_particles_vtu(const std::filesystem::path& path, const Particles& p) {
  std::vector<std::uint32_t> rows;
  rows.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k))
      rows.push_back(static_cast<std::uint32_t>(k));
  const std::size_t n = rows.size();
  std::string s;
  s.reserve(200 * n + 4096);
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n<UnstructuredGrid>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(n) +
       "\">\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  append_point_data(s, p, rows);
  s += "</PointData>\n<Points>\n";
  append(s, {"Float64", "Points", 3}, flatten(p.x, rows));
  s += "</Points>\n<Cells>\n";
  std::vector<std::int32_t> conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
  for (std::size_t k = 0; k < n; ++k) {
    conn[k] = static_cast<std::int32_t>(k);
    offs[k] = static_cast<std::int32_t>(k + 1);
  }
  append(s, {"Int32", "connectivity", 1}, conn);
  append(s, {"Int32", "offsets", 1}, offs);
  append(s, {"UInt8", "types", 1}, types);
  s += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  write_atomically(path, [&](std::ostream& o) { o << s; });
}

void write_particles_pvtu(const std::filesystem::path& path,
                          const std::vector<std::string>& pieces) {
  write_pvtu(path, point_arrays, false, pieces);
}

void write_pvtu(const std::filesystem::path& path, const std::vector<PvtuArray>& arrays,
                bool cell_data, const std::vector<std::string>& pieces) {
  write_atomically(path, [&](std::ostream& o) {
    const char* data = cell_data ? "PCellData" : "PPointData";
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
         "<PUnstructuredGrid GhostLevel=\"0\">\n<"
      << data << ">\n";
    for (const PvtuArray& a : arrays)
      o << "<PDataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\""
        << a.components << "\"/>\n";
    o << "</" << data << ">\n<PPoints>\n<PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n"
      << "</PPoints>\n";
    for (const std::string& p : pieces)
      o << "<Piece Source=\"" << p << "\"/>\n";
    o << "</PUnstructuredGrid>\n</VTKFile>\n";
  });
}

std::filesystem::path piece_file(const std::filesystem::path& dir, int rank) {
  std::string r = std::to_string(rank);
  r.insert(0, r.size() < 4 ? 4 - r.size() : 0, '0');
  return dir / ("rank_" + r + ".vtu");
}

std::vector<std::string> piece_sources(const std::filesystem::path& pvtu,
                                       const std::vector<std::filesystem::path>& files) {
  std::vector<std::string> out;
  out.reserve(files.size());
  for (const std::filesystem::path& f : files)
    out.push_back(f.lexically_relative(pvtu.parent_path()).generic_string());
  return out;
}

void VtkSeries::write_particles(const Particles& p, double time) {
  const std::filesystem::path file = next_file();
  write_particles_vtu(file, p);
  add(time);
}

std::string VtkSeries::stem(std::size_t k) const {
  return name_ + "_" + std::to_string(k);
}

std::filesystem::path VtkSeries::next_file() const {
  return dir_ / (stem(entries_.size()) + ".vtu");
}

void VtkSeries::add(double time) {
  entries_.emplace_back(time, next_file().filename().string());
  write_pvd();
}

std::filesystem::path VtkSeries::next_piece_dir() const {
  return dir_ / stem(entries_.size());
}

std::filesystem::path VtkSeries::next_pvtu() const {
  return dir_ / (stem(entries_.size()) + ".pvtu");
}

void VtkSeries::add_pieces(double time) {
  entries_.emplace_back(time, next_pvtu().filename().string());
  write_pvd();
}

void VtkSeries::restore(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  write_pvd();
  // The numbers go on without gaps, so the first missing one ends the stale
  // tail; a snapshot is a .vtu, or a .pvtu with its directory of pieces.
  for (std::size_t k = entries_.size();; ++k) {
    const std::string s = stem(k);
    std::error_code ec;
    const bool vtu = std::filesystem::remove(dir_ / (s + ".vtu"), ec);
    const bool pvtu = std::filesystem::remove(dir_ / (s + ".pvtu"), ec);
    const bool pieces = std::filesystem::remove_all(dir_ / s, ec) > 0;
    if (!vtu && !pvtu && !pieces)
      break;
  }
}

void VtkSeries::write_pvd() const {
  write_atomically(pvd_, [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
      << std::setprecision(12);
    for (const auto& [t, f] : entries_)
      o << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
    o << "</Collection>\n</VTKFile>\n";
  });
}

} // namespace cemdem
