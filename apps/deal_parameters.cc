#include "apps/deal_parameters.h"

#include "dem/error.h"
#include "dem/text.h"

#include <deal.II/base/parameter_handler.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace cemdem {

namespace {

// deal.II's messages span several indented lines; a user gets one.
std::string one_line(const dealii::ExceptionBase& e) {
  std::ostringstream s;
  e.print_info(s);
  std::string out;
  bool space = false;
  for (char c : s.str()) {
    if (c == '\n' || c == ' ' || c == '\t') {
      space = !out.empty();
      continue;
    }
    if (space)
      out += ' ';
    space = false;
    out += c;
  }
  return out;
}

// deal.II's patterns accept a denormal or an underflowing double ("1e-320")
// that its get_double() then refuses with a stack trace, and no physical
// parameter is one: every number in every value (lists too, used or not) must
// be 0 or a normal double. Returns the offending token, or "".
std::string abnormal_number(const std::string& value) {
  for (const std::string& item : split(value, ',')) {
    std::istringstream words(item);
    for (std::string w; words >> w;) {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end != w.c_str() + w.size() || w.find_first_of("0123456789") == std::string::npos)
        continue; // not a number: the patterns judge it
      if (errno == ERANGE || (v != 0 && !std::isnormal(v) && !std::isnan(v)))
        return w;
    }
  }
  return "";
}

void check_numbers(const nlohmann::json& tree, const std::string& prefix, const std::string& file) {
  for (const auto& [key, value] : tree.items()) {
    const std::string path = prefix.empty() ? key : prefix + "/" + key;
    if (value.is_object()) {
      check_numbers(value, path, file);
      continue;
    }
    if (!value.is_string())
      continue;
    const std::string bad = abnormal_number(value.get<std::string>());
    if (!bad.empty())
      throw Error(file + ": parameter '" + path + "' = '" + value.get<std::string>() + "': " + bad +
                  " is not a physical value (a denormal or out of the double range: use 0 or a "
                  "number between 2.2e-308 and 1.8e308 in magnitude)");
  }
}

// The parameter tree as JSON. deal.II takes a value's bytes as they are; JSON
// (and so summary.json and the checkpoint's case identity) takes UTF-8 only:
// a value that is not (a file name in Latin-1) is refused naming its entry,
// the key on the line of the ShortJSON text where the parser stopped.
nlohmann::json parameter_tree(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const std::size_t line = text.rfind('\n', at);
    const std::size_t begin = line == std::string::npos ? 0 : line;
    const std::size_t open = text.find('"', begin);
    const std::size_t close = open == std::string::npos ? open : text.find('"', open + 1);
    const std::string key = close == std::string::npos || close > at
                                ? std::string("?")
                                : text.substr(open + 1, close - open - 1);
    throw Error(file + ": the value of parameter '" + key +
                "' is not UTF-8 text (write it in UTF-8 or ASCII)");
  }
}

} // namespace

std::string one_line_message(const std::exception& e) {
  if (const auto* d = dynamic_cast<const dealii::ExceptionBase*>(&e))
    return one_line(*d);
  std::string s = e.what();
  for (std::size_t k; (k = s.find('\n')) != std::string::npos;)
    s.replace(k, 1, k + 1 == s.size() ? "" : "; ");
  return s;
}

DealParameterSet::DealParameterSet() : prm_(std::make_unique<dealii::ParameterHandler>()) {}
DealParameterSet::~DealParameterSet() = default;

void DealParameterSet::parse(const std::string& file, const std::vector<std::string>& overrides) {
  file_ = file;
  if (!std::filesystem::is_regular_file(file))
    throw Error(file + ": no such parameter file");
  try {
    prm_->parse_input(file, "", false, false);
  } catch (const dealii::ExceptionBase& e) {
    // deal.II's parser messages name the file and the line already.
    throw Error(one_line(e));
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos)
      throw Error("--set " + o + ": expected section/parameter=value");
    std::string key = o.substr(0, eq);
    const std::string value = o.substr(eq + 1);
    std::vector<std::string> parts;
    std::size_t b = 0;
    for (std::size_t s; (s = key.find('/', b)) != std::string::npos; b = s + 1)
      parts.push_back(key.substr(b, s - b));
    const std::string name = key.substr(b);
    // Back at the top level also when the override is refused: the handler
    // stays usable (a fuzz target parses many inputs with one).
    std::size_t entered = 0;
    try {
      for (const std::string& p : parts) {
        prm_->enter_subsection(p);
        ++entered;
      }
      // get() throws for an undeclared entry: check before setting.
      prm_->get(name);
      prm_->set(name, value);
    } catch (const dealii::ExceptionBase& e) {
      for (; entered > 0; --entered)
        prm_->leave_subsection();
      throw Error("--set " + o + ": " + one_line(e));
    }
    for (; entered > 0; --entered)
      prm_->leave_subsection();
  }
  check_numbers(parameter_tree(json(), file), "", file);
}

void DealParameterSet::print(std::ostream& out) const {
  prm_->print_parameters(out, dealii::ParameterHandler::PRM);
}

std::string DealParameterSet::json() const {
  std::ostringstream s;
  prm_->print_parameters(s, dealii::ParameterHandler::ShortJSON);
  return s.str();
}

std::string DealParameterSet::values() const {
  std::ostringstream s;
  prm_->print_parameters(s, dealii::ParameterHandler::ShortPRM);
  return s.str();
}

void DealParameterSet::restore(const std::string& values) {
  try {
    prm_->parse_input_from_string(values, "restored values", false);
  } catch (const dealii::ExceptionBase& e) {
    throw Error(one_line(e));
  }
}

void DealParameterSet::enter_subsection(const std::string& name) {
  prm_->enter_subsection(name);
  sections_.push_back(name);
}
void DealParameterSet::leave_subsection() {
  prm_->leave_subsection();
  sections_.pop_back();
}

void DealParameterSet::declare_double(const std::string& name, double value, double min, double max,
                                      const std::string& doc) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  prm_->declare_entry(name, s.str(), dealii::Patterns::Double(min, max), doc);
}
void DealParameterSet::declare_integer(const std::string& name, long value, long min, long max,
                                       const std::string& doc) {
  prm_->declare_entry(name, std::to_string(value),
                      dealii::Patterns::Integer(static_cast<int>(min), static_cast<int>(max)), doc);
}
void DealParameterSet::declare_bool(const std::string& name, bool value, const std::string& doc) {
  prm_->declare_entry(name, value ? "true" : "false", dealii::Patterns::Bool(), doc);
}
void DealParameterSet::declare_selection(const std::string& name, const std::string& value,
                                         const std::string& choices, const std::string& doc) {
  prm_->declare_entry(name, value, dealii::Patterns::Selection(choices), doc);
}
void DealParameterSet::declare_string(const std::string& name, const std::string& value,
                                      const std::string& doc) {
  prm_->declare_entry(name, value, dealii::Patterns::Anything(), doc);
}
void DealParameterSet::declare_doubles(const std::string& name, const std::string& value,
                                       double min, double max, const std::string& doc) {
  prm_->declare_entry(name, value, dealii::Patterns::List(dealii::Patterns::Double(min, max)), doc);
}

// The getters translate deal.II's exceptions (multi-line, with a stack trace)
// into the one-line Error naming the file and the parameter.
template <typename F>
auto DealParameterSet::translated(const std::string& name, F&& get) const {
  try {
    return get();
  } catch (const dealii::ExceptionBase& e) {
    throw Error(file_ + ": parameter '" + path(name) + "': " + one_line(e));
  }
}

double DealParameterSet::get_double(const std::string& name) const {
  return translated(name, [&] { return prm_->get_double(name); });
}
long DealParameterSet::get_integer(const std::string& name) const {
  return translated(name, [&] { return prm_->get_integer(name); });
}
bool DealParameterSet::get_bool(const std::string& name) const {
  return translated(name, [&] { return prm_->get_bool(name); });
}
std::string DealParameterSet::get(const std::string& name) const {
  return translated(name, [&] { return prm_->get(name); });
}

std::vector<double> DealParameterSet::get_doubles(const std::string& name) const {
  std::vector<double> out;
  std::stringstream ss(prm_->get(name));
  std::string item;
  while (std::getline(ss, item, ','))
    if (item.find_first_not_of(" \t") != std::string::npos)
      out.push_back(std::stod(item));
  return out;
}

std::string DealParameterSet::path(const std::string& name) const {
  std::string p;
  for (const std::string& s : sections_)
    p += s + "/";
  return p + name;
}

} // namespace cemdem
