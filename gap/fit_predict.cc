// Predictions of the fitted models, residuals and fingerprints (gap/fit.h).

#include "gap/fit.h"
#include "gap/fit_model.h"

#include <cmath>

namespace cemdem::gap {

using namespace model;

Prediction predict(const Response& r, std::size_t t, double m) {
  if (r.magnitudes.size() < 2 || !(m >= r.magnitudes.front() && m <= r.magnitudes.back()))
    fail(effect_name(r) + ": magnitude " + num(m) +
         " is outside its measured magnitudes (no extrapolation)");
  const Weights w = locate(r.magnitudes, m);
  for (const auto* rows : {&r.mean, &r.sem})
    if (rows->size() != r.magnitudes.size() || t >= (*rows)[w.k].size() ||
        t >= (*rows)[w.k + 1].size())
      fail(effect_name(r) + ": no target " + std::to_string(t) + " in its runs");
  const double mean = (1 - w.u) * r.mean[w.k][t] + w.u * r.mean[w.k + 1][t];
  const double var = (1 - w.u) * sq(r.sem[w.k][t]) + w.u * sq(r.sem[w.k + 1][t]);
  return {mean, std::sqrt(var)};
}

Prediction predict(const std::vector<Response>& candidates, const Fit& f, std::size_t t) {
  if (f.magnitudes.empty() || candidates.empty()) {
    if (candidates.empty())
      fail("no candidates to predict the null model from");
    const Response& r = candidates.front();
    const std::size_t b = baseline_index(r);
    return {r.mean[b][t], r.sem[b][t]};
  }
  // The changes add (the pair model of the header); the baseline runs' variance
  // enters with the weight |Σ w_base − (E − 1)| as in Model::chi2, counting as
  // baseline weight the runs an effect reuses where it cannot act.
  double mean = 0, var = 0, w_base = 1.0 - static_cast<double>(f.magnitudes.size());
  const Response* base = nullptr;
  for (const Magnitude& m : f.magnitudes) {
    const Response* r = nullptr;
    for (const Response& c : candidates)
      if (c.effect == m.effect)
        r = &c;
    if (!r)
      fail("the fit names '" + m.effect + "', which is not a candidate");
    const std::size_t b = baseline_index(*r);
    const Prediction y = predict(*r, t, m.value);
    const Weights w = locate(r->magnitudes, m.value);
    mean += y.mean - r->mean[b][t];
    const double wb = baseline_weight(*r, b, w, t);
    var += sq(y.sem) - wb * sq(r->sem[b][t]);
    w_base += wb;
    base = r;
  }
  const std::size_t b = baseline_index(*base);
  mean += base->mean[b][t];
  var += std::abs(w_base) * sq(base->sem[b][t]);
  return {mean, std::sqrt(std::max(0.0, var))};
}

double residual(const Target& target, double y, double sem) {
  return miss(target.kind, y, target.reference) / std::sqrt(sq(target.reference_sigma) + sq(sem));
}

std::vector<double> fingerprint(const std::vector<Target>& targets, const Response& response,
                                double m) {
  const std::size_t b = baseline_index(response);
  std::vector<double> out;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!targets[t].calibrate)
      continue;
    const Prediction y = predict(response, t, m);
    out.push_back((y.mean - response.mean[b][t]) /
                  std::sqrt(sq(targets[t].reference_sigma) + sq(y.sem)));
  }
  return out;
}

double cosine(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    fail("cosine of fingerprints of different lengths");
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

std::vector<std::vector<double>> cosine_matrix(const std::vector<std::vector<double>>& fps) {
  std::vector<std::vector<double>> c(fps.size(), std::vector<double>(fps.size()));
  for (std::size_t i = 0; i < fps.size(); ++i)
    for (std::size_t j = 0; j < fps.size(); ++j)
      c[i][j] = cosine(fps[i], fps[j]);
  return c;
}

} // namespace cemdem::gap
