#pragma once
// The stress servo of PFC-style DEM boundaries, the one place with its law.
//
// A boundary of area A whose contacts have total normal stiffness K moves at
//   v = alpha * A * (sigma_measured - sigma_target) / (K * dt),
// bounded by |v| <= v_max: in one step it then removes the fraction alpha of
// the stress error it would remove if the particles did not move. alpha in
// (0, 1) trades speed for overshoot (0.1-0.5 is usual). With no contacts the
// boundary moves towards the particles at v_max.
// The sign convention: v > 0 moves the boundary away from the particles
// (relieving stress).

#include <algorithm>

namespace cemdem {

struct ServoGain {
  double alpha = 0.3;     // fraction of the stress error removed per step [-]
  double max_speed = 1.0; // bound on the boundary speed [m/s]
};

inline double servo_speed(const ServoGain& g, double area, double stiffness, double dt,
                          double sigma, double target) {
  if (!(stiffness > 0))
    return -g.max_speed;
  const double v = g.alpha * area * (sigma - target) / (stiffness * dt);
  return std::clamp(v, -g.max_speed, g.max_speed);
}

} // namespace cemdem
