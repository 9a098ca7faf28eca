#pragma once
// The stress servo of PFC-style DEM boundaries, the one place with its law.
//
// A boundary of area A whose contacts have total normal stiffness K moves at
//   v = alpha * A * (sigma_measured - sigma_target) / (K * dt),
// bounded by |v| <= v_max: in one step it then removes the fraction alpha of
// the stress error it would remove if the particles did not move. alpha in
// (0, 1) trades speed for overshoot (0.1-0.5 is usual). With no contacts the
// boundary moves towards the particles at v_max. The platens use it as it is:
// they servo only while the specimen consolidates, and come to rest with it.
// The sign convention: v > 0 moves the boundary away from the particles
// (relieving stress).

#include <algorithm>

namespace cemdem {

struct ServoGain {
  double alpha = 0.3;     // fraction of the stress error removed per step [-]
  double max_speed = 1.0; // bound on the boundary speed [m/s]
  double beta = 0.0;      // integral action: fraction of the proportional speed
                          // added to the boundary's integral speed per step [-]
};

// The law above before its bound (stiffness > 0).
inline double proportional_speed(const ServoGain& g, double area, double stiffness, double dt,
                                 double sigma, double target) {
  return g.alpha * area * (sigma - target) / (stiffness * dt);
}

inline double servo_speed(const ServoGain& g, double area, double stiffness, double dt,
                          double sigma, double target) {
  if (!(stiffness > 0))
    return -g.max_speed;
  return std::clamp(proportional_speed(g, area, stiffness, dt, sigma, target), -g.max_speed,
                    g.max_speed);
}

// With integral action. A boundary that must move at a steady speed v_d to
// hold its stress (a ring while the specimen dilates under it in shear) lags
// under the proportional law alone by
//   sigma - target = v_d K dt / (alpha A),
// for the rings of the paper-scale uncemented specimen about 10 % of the cell
// pressure. `integral` [m/s], the boundary's own state, gathers beta times the
// proportional speed every step and supplies v_d, so the lag decays to zero.
// For a contact stiffness K the loop is, with e the stress error and j the
// last step's integral in stress units (K dt / A times the integral speed),
//   e' = (1 - alpha (1 + beta)) e - j,   j' = j + beta alpha e,
// whose roots solve lambda^2 - (2 - alpha (1 + beta)) lambda + 1 - alpha = 0:
// stable for every alpha, beta in (0, 1], without overshoot while
// alpha (1 + beta)^2 >= 4 beta (about beta <= alpha / 4), and the lag's slow
// mode shrinks by about (1 - beta) per step. Grains that yield under the
// boundary respond less stiffly than its contacts, which lowers the loop's
// effective alpha: keep beta well below alpha / 4. The integral is bounded by the
// speed bound (no wind-up) and cleared when the boundary loses its contacts.
inline double servo_speed(const ServoGain& g, double area, double stiffness, double dt,
                          double sigma, double target, double& integral) {
  if (!(stiffness > 0)) {
    integral = 0;
    return -g.max_speed;
  }
  const double v = proportional_speed(g, area, stiffness, dt, sigma, target);
  integral = std::clamp(integral + g.beta * v, -g.max_speed, g.max_speed);
  return std::clamp(v + integral, -g.max_speed, g.max_speed);
}

} // namespace cemdem
