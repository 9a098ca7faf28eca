#pragma once
// The two string chores every reader of text input does: the one place that
// has them (particle files, reference CSVs, campaign lists, selections).

#include <sstream>
#include <string>
#include <vector>

namespace cemdem {

// `s` without leading and trailing blanks (space, tab, carriage return).
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// The fields of `s` between `sep`, each trimmed; empty fields are kept.
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string field;
  while (std::getline(ss, field, sep))
    out.push_back(trim(field));
  return out;
}

} // namespace cemdem
