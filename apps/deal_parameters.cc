#include "apps/deal_parameters.h"

#include "dem/error.h"

#include <deal.II/base/parameter_handler.h>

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

} // namespace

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
    try {
      for (const std::string& p : parts)
        prm_->enter_subsection(p);
      // get() throws for an undeclared entry: check before setting.
      prm_->get(name);
      prm_->set(name, value);
      for (std::size_t k = 0; k < parts.size(); ++k)
        prm_->leave_subsection();
    } catch (const dealii::ExceptionBase& e) {
      throw Error("--set " + o + ": " + one_line(e));
    }
  }
}

void DealParameterSet::print(std::ostream& out) const {
  prm_->print_parameters(out, dealii::ParameterHandler::PRM);
}

std::string DealParameterSet::json() const {
  std::ostringstream s;
  prm_->print_parameters(s, dealii::ParameterHandler::ShortJSON);
  return s.str();
}

void DealParameterSet::enter_subsection(const std::string& name) {
  prm_->enter_subsection(name);
  sections_.push_back(name);
}
void DealParameterSet::leave_subsection() {
  prm_->leave_subsection();
  sections_.pop_back();
}

void DealParameterSet::declare_double(const std::string& name, double value, double min,
                                      double max, const std::string& doc) {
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
  prm_->declare_entry(name, value, dealii::Patterns::List(dealii::Patterns::Double(min, max)),
                      doc);
}

double DealParameterSet::get_double(const std::string& name) const { return prm_->get_double(name); }
long DealParameterSet::get_integer(const std::string& name) const { return prm_->get_integer(name); }
bool DealParameterSet::get_bool(const std::string& name) const { return prm_->get_bool(name); }
std::string DealParameterSet::get(const std::string& name) const { return prm_->get(name); }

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
