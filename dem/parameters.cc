#include "dem/parameters.h"

#include "dem/error.h"

namespace cemdem {

Vec3 ParameterSet::get_vec3(const std::string& name) const {
  const std::vector<double> v = get_doubles(name);
  if (v.size() != 3)
    fail(name, "expected three comma-separated numbers (x, y, z)");
  return {v[0], v[1], v[2]};
}

void ParameterSet::fail(const std::string& name, const std::string& why) const {
  throw Error(source() + ": parameter '" + path(name) + "' = '" + get(name) + "': " + why);
}

} // namespace cemdem
