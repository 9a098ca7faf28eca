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

template <typename T>
void array(std::string& out, const char* type, const char* name, int components,
           const std::vector<T>& data) {
  out += "<DataArray type=\"";
  out += type;
  out += "\" Name=\"";
  out += name;
  out += "\" NumberOfComponents=\"" + std::to_string(components) + "\" format=\"binary\">\n";
  append_vtk_binary(out, data.data(), data.size() * sizeof(T));
  out += "\n</DataArray>\n";
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v) {
    out.push_back(a.x);
    out.push_back(a.y);
    out.push_back(a.z);
  }
  return out;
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

void VtkSeries::write_particles(const Particles& p, double time) {
  const std::string file = name_ + "_" + std::to_string(entries_.size()) + ".vtu";
  const std::size_t n = p.size();
  std::string s;
  s.reserve(200 * n + 4096);
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n<UnstructuredGrid>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" +
       std::to_string(n) + "\">\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  array(s, "Float64", "radius", 1, p.radius);
  std::vector<std::int64_t> ids(p.id.begin(), p.id.end());
  array(s, "Int64", "id", 1, ids);
  std::vector<std::int32_t> mat(p.material.begin(), p.material.end());
  array(s, "Int32", "material", 1, mat);
  array(s, "Float64", "velocity", 3, flatten(p.v));
  array(s, "Float64", "angular_velocity", 3, flatten(p.w));
  array(s, "Float64", "force", 3, flatten(p.f));
  s += "</PointData>\n<Points>\n";
  array(s, "Float64", "Points", 3, flatten(p.x));
  s += "</Points>\n<Cells>\n";
  std::vector<std::int32_t> conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
  for (std::size_t k = 0; k < n; ++k) {
    conn[k] = static_cast<std::int32_t>(k);
    offs[k] = static_cast<std::int32_t>(k + 1);
  }
  array(s, "Int32", "connectivity", 1, conn);
  array(s, "Int32", "offsets", 1, offs);
  array(s, "UInt8", "types", 1, types);
  s += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  write_atomically(dir_ / file, [&](std::ostream& o) { o << s; });
  entries_.emplace_back(time, file);
  write_pvd();
}

std::filesystem::path VtkSeries::next_file() const {
  return dir_ / (name_ + "_" + std::to_string(entries_.size()) + ".vtu");
}

void VtkSeries::add(double time) {
  entries_.emplace_back(time, next_file().filename().string());
  write_pvd();
}

void VtkSeries::restore(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  write_pvd();
  // The numbers go on without gaps, so the first missing one ends the stale tail.
  for (std::size_t k = entries_.size();; ++k) {
    std::error_code ec;
    if (!std::filesystem::remove(dir_ / (name_ + "_" + std::to_string(k) + ".vtu"), ec))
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
