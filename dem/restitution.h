#pragma once
// The map between the damping ratio of the contact dashpots and the coefficient
// of restitution of a normal impact.
//
// Model (hertz_mindlin.h): Hertz spring F_el = (4/3) E* sqrt(R*) U^(3/2) with a
// Tsuji-type dashpot c = 2 beta sqrt(m* k_t), k_t = dF_el/dU = 2 E* sqrt(R* U),
// total normal force clamped at zero (never attractive). Scaling the overlap
// by L and time by tau = sqrt(m* / ((4/3) E* sqrt(R* L))), with L chosen so
// that the scaled impact speed is 1, gives the parameter-free equation
//
//     u'' = -max(0, u^(3/2) + 2 sqrt(3/2) beta u^(1/4) u'),  u(0) = 0, u'(0) = 1,
//
// so the restitution e = -u'(t_end) at the first return u(t_end) = 0 depends on
// beta alone, not on the impact speed, the sizes or the stiffness. Because the
// force is clamped, the sphere leaves the contact with u' < 0 when the clamp
// holds; e is the speed at u = 0.

namespace cemdem {

// Restitution coefficient of a normal impact for damping ratio beta >= 0.
double restitution_for_damping_ratio(double beta);

// Damping ratio beta giving restitution e, for 0 < e <= 1 (bisection on the
// equation above, |e(beta) - e| < 1e-9). Throws cemdem::Error outside (0, 1].
double damping_ratio_for_restitution(double e);

} // namespace cemdem
