// The report side of gap/fit.h: model names, verdict names and JSON. NaN (a
// Laplace approximation that does not apply) is written as null.

#include "gap/fit.h"

namespace cemdem::gap {

std::string Fit::name() const {
  if (magnitudes.empty())
    return "null";
  std::string s = magnitudes[0].effect;
  for (std::size_t i = 1; i < magnitudes.size(); ++i)
    s += " + " + magnitudes[i].effect;
  return s;
}

const char* to_string(Verdict v) {
  constexpr const char* names[] = {"no_gap", "none", "effect", "pair", "ambiguous"};
  return names[static_cast<int>(v)];
}

nlohmann::json to_json(const Fit& f) {
  nlohmann::json mags = nlohmann::json::array();
  for (const Magnitude& g : f.magnitudes)
    mags.push_back({{"effect", g.effect},
                    {"binary", g.binary},
                    {"value", g.value},
                    {"sigma", g.sigma},
                    {"interval", {g.lower, g.upper}},
                    {"range", {g.range_low, g.range_high}},
                    {"on_bound", g.on_bound},
                    {"at_bound", g.at_bound}});
  return {{"model", f.name()},
          {"magnitudes", mags},
          {"chi2", f.chi2},
          {"n", f.n},
          {"k", f.k},
          {"bic", f.bic},
          {"ln_z", f.ln_z},
          {"ln_z_laplace",
           std::isnan(f.ln_z_laplace) ? nlohmann::json() : nlohmann::json(f.ln_z_laplace)},
          {"explained_share", f.explained}};
}

nlohmann::json to_json(const Diagnosis& d) {
  nlohmann::json ranked = nlohmann::json::array();
  for (const Fit& f : d.ranked)
    ranked.push_back(to_json(f));
  return {{"verdict", to_string(d.verdict)},
          {"winners", d.winners},
          {"explanation", d.explanation},
          {"null", to_json(d.null)},
          {"chi2_null_quantile", d.chi2_null_quantile},
          {"ranked", ranked},
          {"effects", d.effects},
          {"fingerprint_magnitudes", d.fingerprint_magnitudes},
          {"fingerprints", d.fingerprints},
          {"cosine", d.cosine}};
}

} // namespace cemdem::gap
