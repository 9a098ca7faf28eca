#pragma once
// Helpers of the laws' tests: the laws of a list of `--set` overrides, read
// through the registry as a case reads them (MapParameters stands in for
// deal.II's ParameterHandler).

#include "../dem_effects/effects_support.h"

#include "dem/laws/registry.h"

#include <sstream>
#include <string>
#include <vector>

namespace cemdem::test {

inline LawChoice choose_laws(const std::vector<std::string>& overrides) {
  MapParameters prm;
  declare_law_parameters(prm);
  for (const std::string& o : overrides)
    if (!prm.set(o))
      throw Error("test: no parameter for " + o);
  return parse_laws(prm);
}

inline std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The overrides that select the linear spring-dashpot law with these constants.
inline std::vector<std::string> linear_law_settings(double kn, double kt_over_kn, double e,
                                                    bool tension) {
  const std::string sub = "Contact/linear spring-dashpot/";
  return {"Contact/law=linear spring-dashpot", sub + "normal stiffness=" + number(kn),
          sub + "tangential stiffness ratio=" + number(kt_over_kn),
          sub + "restitution coefficient=" + number(e),
          sub + "dashpot tension=" + std::string(tension ? "true" : "false")};
}

} // namespace cemdem::test
