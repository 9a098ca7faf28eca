// The stress servo of triaxial/servo.h on the boundary it was derived for: a
// wall of area A against contacts of stiffness K, pushed by a specimen that
// drifts at a steady speed v_d (a ring over a dilating specimen in shear),
//   sigma_{n+1} = sigma_n + (K / A) (v_d - v_n) dt.
// The proportional law settles at the lag v_d K dt / (alpha A) above the
// target; with integral action the lag vanishes, decaying by the slow root of
//   lambda^2 - (2 - alpha (1 + beta)) lambda + 1 - alpha = 0
// per step.

#include "triaxial/servo.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cemdem;

namespace {

// A ring of the paper-scale specimen: 4.5 m radius, 0.2 m high, 1e10 N/m of
// contacts, the DEM step, a radial drift of 0.05 m/s, 100 kPa.
constexpr double area = 2 * 3.141592653589793 * 4.5 * 0.2, stiffness = 1e10, dt = 5.5e-5;
constexpr double drift = 0.05, target = 100e3;

struct Plant {
  double sigma = target;
  void step(double v) { sigma += stiffness / area * (drift - v) * dt; }
};

} // namespace

TEST_CASE("A proportional servo lags a drifting specimen by v_d K dt / (alpha A)", "[servo]") {
  const ServoGain g{0.5, 1.0, 0.0};
  Plant plant;
  for (int n = 0; n < 200; ++n)
    plant.step(servo_speed(g, area, stiffness, dt, plant.sigma, target));
  CHECK(plant.sigma - target == Approx(drift * stiffness * dt / (g.alpha * area)).epsilon(1e-9));
}

TEST_CASE("With integral action the servo's lag decays to zero by the slow root", "[servo]") {
  // Distinct real roots (alpha (1 + beta)^2 > 4 beta), so that the error is
  // soon the slow mode alone.
  const ServoGain g =
      GENERATE(ServoGain{0.5, 1.0, 0.02}, ServoGain{0.5, 1.0, 0.1}, ServoGain{0.2, 1.0, 0.02});
  const double b = 2 - g.alpha * (1 + g.beta);
  const double slow = 0.5 * (b + std::sqrt(b * b - 4 * (1 - g.alpha)));
  const double lag = drift * stiffness * dt / (g.alpha * area); // the proportional law's
  INFO("alpha " << g.alpha << ", beta " << g.beta << ", slow root " << slow);
  Plant plant;
  double integral = 0, ratio = 0;
  for (int n = 0; n < 20000; ++n) {
    const double e = plant.sigma - target;
    plant.step(servo_speed(g, area, stiffness, dt, plant.sigma, target, integral));
    // The decay, read where the error is small but far above round-off.
    if (ratio == 0 && std::abs(e) < 1e-4 * lag && n > 10)
      ratio = (plant.sigma - target) / e;
  }
  CHECK(ratio == Approx(slow).epsilon(1e-6));
  CHECK(std::abs(plant.sigma - target) < 1e-9 * lag);
  CHECK(integral == Approx(drift).epsilon(1e-12)); // the integral supplies v_d
}

TEST_CASE("A servo without contacts clears its integral and moves in at the speed bound",
          "[servo]") {
  const ServoGain g{0.5, 0.2, 0.02};
  double integral = 0.15;
  CHECK(servo_speed(g, area, 0.0, dt, 0.0, target, integral) == -0.2);
  CHECK(integral == 0.0);
}
