#pragma once
// PNG figures through gnuplot, failing soft: a machine without gnuplot (or a
// gnuplot that fails) still gets every CSV and ParaView file, the script
// beside them, and one note. Each PNG appears whole or not at all: the script
// draws PATH.part (use png_output()) and run_gnuplot() renames it.

#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace cemdem {

// The gnuplot line that sends the next plot to `png`.
std::string png_output(const std::filesystem::path& png);

// Writes `script` atomically with what `fill` puts in it and runs gnuplot on
// it; the PNGs it draws are `pngs`. Returns false (the caller notes it once)
// when gnuplot is absent or fails.
bool run_gnuplot(const std::filesystem::path& script,
                 const std::vector<std::filesystem::path>& pngs,
                 const std::function<void(std::ostream&)>& fill);

// A path quoted for a gnuplot string.
std::string quoted(const std::filesystem::path& p);

// The columns of a CSV file's header line by name, numbered from 1 as
// gnuplot's `using` takes them (empty when the file cannot be read).
std::map<std::string, int> csv_columns(const std::filesystem::path& csv);

} // namespace cemdem
