// The normal damping that gives a contact law a chosen coefficient of restitution.
//
// The hooke and hertz laws damp with gamma_n = D sqrt(k m*) (k = k_n, or the Hertz stiffness
// S_n = 2 E* sqrt(R* delta)). Both laws are scale-free: the restitution of a head-on impact
// depends on D alone, not on the impact speed, the masses or the moduli. When the damped
// normal force may pull (limit_damping = false), D has a closed form: hooke 2 zeta with
// zeta = -ln e / sqrt(pi^2 + ln^2 e), hertz -2 sqrt(5/6) beta with beta = ln e /
// sqrt(ln^2 e + pi^2) (Tsuji et al. 1992; exact for the Hertz law too, to the precision of the
// integration below). When the force is clamped at zero (dry contacts that never pull), the
// spheres part as soon as the damping cancels the spring, earlier and faster: the closed form's
// D gives e = 0.325 for a set 0.2, 0.55 for 0.5 and 0.808 for 0.8 (Hertz). There D is found
// by integrating the dimensionless impact and bisecting on D, so that the restitution is the
// one the user set whichever choice is made.
#pragma once

namespace mesopart {

enum class NormalModel;

/// D = gamma_n / sqrt(k m*) for restitution e in (0, 1] (hooke and hertz). `no_attraction`:
/// the normal force is clamped at f_n >= 0. Deterministic; memoised (thread-safe), so each
/// distinct (law, e, clamp) is integrated once per process.
double normal_damping_for_restitution(NormalModel normal, double e, bool no_attraction);

/// The restitution that damping D gives (the integration behind the above, for tests and the
/// docs' figures).
double restitution_for_normal_damping(NormalModel normal, double damping, bool no_attraction);

}  // namespace mesopart
