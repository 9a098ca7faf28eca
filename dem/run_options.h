#pragma once
// What the command line passes to every scenario's run.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace cemdem {

struct RunOptions {
  std::filesystem::path case_file;   // the .prm, for messages and relative paths
  std::filesystem::path output_dir;  // DIR
  nlohmann::json parameters;         // every parameter as read, for summary.json
  bool progress = true;              // print the progress line
};

} // namespace cemdem
