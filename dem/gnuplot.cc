#include "dem/gnuplot.h"

#include "dem/atomic_file.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

namespace cemdem {

namespace {
std::filesystem::path part(const std::filesystem::path& p) {
  return p.string() + ".part";
}
} // namespace

std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q += p.string();
  q += '\'';
  return q;
}

std::map<std::string, int> csv_columns(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> col;
  std::istringstream s(line);
  std::string name;
  int k = 1;
  while (std::getline(s, name, ','))
    col[name] = k++;
  return col;
}

std::string png_output(const std::filesystem::path& png) {
  return "set output " + quoted(part(png)) + "\n";
}

bool run_gnuplot(const std::filesystem::path& script,
                 const std::vector<std::filesystem::path>& pngs,
                 const std::function<void(std::ostream&)>& fill) {
  write_atomically(script, fill);
  static const bool available = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  if (!available)
    return false;
  const std::string cmd = "gnuplot " + quoted(script) + " > /dev/null 2>&1";
  const bool ok = std::system(cmd.c_str()) == 0;
  for (const auto& png : pngs) {
    std::error_code ec;
    if (ok)
      std::filesystem::rename(part(png), png, ec);
    else
      std::filesystem::remove(part(png), ec);
  }
  return ok;
}

} // namespace cemdem
