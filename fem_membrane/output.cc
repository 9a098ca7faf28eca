// ParaView output of the deformed shell: one VTU per call plus a PVD series.
//
// The displacement is a Q1 vector field on the DoF handler; DataOut builds the
// patches through a MappingQEulerian, so the file shows the deformed surface
// (no "warp by vector" needed) and also carries the displacement. Cell fields
// are the averages over the four Gauss points of the Green-Lagrange strain, the
// Cauchy membrane resultants (N/m), the current thickness, the bending moments
// (average of the cell's nodes) and the contact pressure set by the coupling.
// Files are written to a temporary name and renamed, so an interrupted run
// never leaves a half-written file, and carry no date, so that a run
// restarted from a checkpoint writes the bytes of one never interrupted.
#include "dealii_side.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/mapping_q_eulerian.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace cemdem::membrane {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  std::ostringstream content;
  body(content);
  const std::string bytes = std::move(content).str();
  const std::string tmp = path + ".tmp";
  // Through write(2), so that a full disk is reported with its errno.
  auto failed = [&](int e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::system_error(e, std::generic_category(), "cannot write " + tmp);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    failed(errno);
  for (std::size_t at = 0; at < bytes.size();) {
    const ssize_t w = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      const int e = w < 0 ? errno : ENOSPC;
      ::close(fd);
      failed(e);
    }
    at += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0)
    failed(errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    failed(errno);
}

namespace {
std::string output_file_name(const std::string& basename, unsigned int k) {
  return basename + "_" + dealii::Utilities::int_to_string(k, 5) + ".vtu";
}

// deal.II's DataOutBase::write_pvd_record without its date line: the series
// of a restarted run must be byte for byte the one of a run never stopped.
void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& records) {
  write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" ByteOrder=\"LittleEndian\">\n"
        << "  <Collection>\n"
        << std::setprecision(12);
    for (const auto& [time, file] : records)
      out << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << file
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}
} // namespace

void Membrane::write_output(const std::string& directory, const std::string& basename) {
  using namespace dealii;
  Impl& m = *impl;
  DealiiSide& ds = *m.dealii_side;
  std::filesystem::create_directories(directory);

  Vector<double> displacement(ds.dof_handler.n_dofs());
  for (unsigned int n = 0; n < m.n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      displacement[ds.node_dof[3 * n + c]] = m.x[n][c] - m.X[n][c];

  const unsigned int n_active = ds.triangulation.n_active_cells();
  const std::vector<PointState> states = point_states();
  const auto moments = bending_moments();
  const char* names[] = {"E_11",
                         "E_22",
                         "E_12",
                         "N_11",
                         "N_22",
                         "N_12",
                         "thickness",
                         "M_11",
                         "M_22",
                         "M_12",
                         "contact_pressure"};
  std::vector<Vector<double>> fields(11, Vector<double>(n_active));
  for (unsigned int a = 0; a < n_active; ++a) {
    const unsigned int c = ds.cell_of_active[a];
    for (unsigned int q = 0; q < 4; ++q) {
      const PointState& s = states[4 * c + q];
      for (unsigned int k = 0; k < 3; ++k) {
        fields[k][a] += 0.25 * s.E[k];
        fields[3 + k][a] += 0.25 * s.N[k];
      }
      fields[6][a] += 0.25 * s.thickness;
    }
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int k = 0; k < 3; ++k)
        fields[7 + k][a] += 0.25 * moments[m.cells[c][v]][k];
    fields[10][a] = m.contact_pressure[c];
  }

  DataOut<2, 3> data_out;
  data_out.attach_dof_handler(ds.dof_handler);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation(
      3, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(displacement, std::vector<std::string>(3, "displacement"),
                           DataOut<2, 3>::type_dof_data, interpretation);
  for (unsigned int k = 0; k < fields.size(); ++k)
    data_out.add_data_vector(fields[k], names[k], DataOut<2, 3>::type_cell_data);
  const MappingQEulerian<2, Vector<double>, 3> mapping(1, ds.dof_handler, displacement);
  data_out.build_patches(mapping, 1);

  DataOutBase::VtkFlags flags;
  flags.time = m.t;
  flags.print_date_and_time = false; // the same state gives the same bytes
  data_out.set_flags(flags);
  const std::string vtu = output_file_name(basename, m.output_counter);
  write_atomically(directory + "/" + vtu, [&](std::ostream& out) { data_out.write_vtu(out); });
  ++m.output_counter;
  m.output_records.emplace_back(m.t, vtu);
  write_pvd(directory + "/" + basename + ".pvd", m.output_records);
}

const std::vector<std::pair<double, std::string>>& Membrane::output_frames() const {
  return impl->output_records;
}

void Membrane::continue_output(const std::string& directory, const std::string& basename,
                               std::vector<std::pair<double, std::string>> frames) {
  Impl& m = *impl;
  m.output_records = std::move(frames);
  m.output_counter = static_cast<unsigned int>(m.output_records.size());
  std::filesystem::create_directories(directory);
  write_pvd(directory + "/" + basename + ".pvd", m.output_records);
  // The numbers go on without gaps, so the first missing one ends the stale tail.
  for (unsigned int k = m.output_counter;; ++k) {
    std::error_code ec;
    if (!std::filesystem::remove(directory + "/" + output_file_name(basename, k), ec))
      break;
  }
}

} // namespace cemdem::membrane
