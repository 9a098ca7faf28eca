// The verdicts of `cemdem gap fidelity` (gap/fidelity.h): a value row agrees
// within 2 σ of the combined uncertainty, a bound holds or is violated.

#include "gap/fidelity.h"

#include <catch2/catch.hpp>

using namespace cemdem::gap;

namespace {
ReferenceRow row(double value, double u, ReferenceKind kind = ReferenceKind::value) {
  ReferenceRow r;
  r.condition.test = "triaxial";
  r.condition.cement_content = 0.05;
  r.condition.confining_pressure = {1e5};
  r.observable = "broken_fraction_end";
  r.value = value;
  r.uncertainty = u;
  r.kind = kind;
  return r;
}
ModelValue model(double mean, double sem) {
  ModelValue m;
  m.replicates = {mean, mean};
  m.mean = mean;
  m.sem = sem;
  return m;
}
} // namespace

TEST_CASE("Fidelity verdicts: a value within 2 sigma of u and sem combined agrees",
          "[gap][fidelity]") {
  // σ = sqrt(0.03² + 0.04²) = 0.05.
  const FidelityRow near = judge(row(0.70, 0.03), model(0.79, 0.04));
  CHECK(near.gap == Approx(1.8));
  CHECK(near.verdict == "agrees");
  CHECK(near.relative == Approx(0.79 / 0.70 - 1));
  const FidelityRow far = judge(row(0.70, 0.03), model(0.48, 0.04));
  CHECK(far.gap == Approx(-4.4));
  CHECK(far.verdict == "differs");
  CHECK(far.relative == Approx(0.48 / 0.70 - 1));
}

TEST_CASE("Fidelity verdicts: a bound holds with gap 0 or is violated by its residual",
          "[gap][fidelity]") {
  const FidelityRow held = judge(row(1.0, 0.1, ReferenceKind::lower_bound), model(1.2, 0));
  CHECK(held.gap == 0);
  CHECK(held.verdict == "holds");
  const FidelityRow broken = judge(row(1.0, 0.1, ReferenceKind::lower_bound), model(0.7, 0));
  CHECK(broken.gap == Approx(-3.0));
  CHECK(broken.verdict == "violated");
  const FidelityRow upper = judge(row(0.0, 0.002, ReferenceKind::upper_bound), model(0.004, 0));
  CHECK(upper.gap == Approx(2.0));
  CHECK(upper.verdict == "violated");
}
