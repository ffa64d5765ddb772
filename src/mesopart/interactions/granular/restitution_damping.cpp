#include "mesopart/interactions/granular/restitution_damping.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/granular/contact_model.hpp"

namespace mesopart {
namespace {

// The impact in units where m* = 1, the impact speed is 1 and the law's stiffness scale is 1
// (hooke: k_n = 1; hertz: E* sqrt(R*) = 1, so S_n = 2 sqrt(delta)): force on the overlap
// coordinate x = delta, approaching with dx/dt = 1.
double dimensionless_force(NormalModel normal, double damping, bool no_attraction, double x,
                           double v) {
  if (!(x > 0.0)) return 0.0;
  double f = 0.0;
  if (normal == NormalModel::hooke) {
    f = -x - damping * v;
  } else {
    const double root = std::sqrt(x);
    f = -(4.0 / 3.0) * x * root - damping * std::sqrt(2.0 * root) * v;
  }
  return no_attraction && f > 0.0 ? 0.0 : f;
}

}  // namespace

double restitution_for_normal_damping(NormalModel normal, double damping, bool no_attraction) {
  if (normal == NormalModel::hkk)
    throw Error("the hkk law's restitution follows from hkk_a and the impact speed",
                "pair.granular");
  // Classical RK4. A contact lasts ~3 time units here (the largest overlap is ~1), resolved in
  // steps of 1e-4, and 100 times finer while the overlap is below 1e-3, where the Hertz
  // damping's delta^(1/4) is not smooth: the closed form for an attracting contact is recovered
  // to ~1e-7 in e (test). A clamped contact ends when the force would pull: from then on the
  // spheres fly apart freely, and the force was ~0 within that last step, so the exit speed is
  // exact to O(dt^2 f').
  auto acc = [&](double x, double v) {
    return dimensionless_force(normal, damping, no_attraction, x, v);
  };
  double x = 0.0, v = 1.0;
  for (long step = 0; step < 100'000'000; ++step) {
    const double dt = x < 1e-3 ? 1e-6 : 1e-4;
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = acc(x + dt * k3x, v + dt * k3v);
    const double x_new = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double v_new = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (v_new < 0.0 && x_new <= 0.0) {
      // Through the undeformed position within this step: interpolate to x = 0.
      const double s = x / (x - x_new);
      return -(v + s * (v_new - v));
    }
    x = x_new;
    v = v_new;
    if (no_attraction && v < 0.0 && acc(x, v) == 0.0) return -v;
    // Overdamped to rest inside (does not happen for the laws here; a guard, not a result).
    if (v >= 0.0 && v < 1e-300 && step > 0) return 0.0;
  }
  throw Error(fmt::format("the restitution integration did not end (damping {})", damping),
              "pair.granular");
}

double normal_damping_for_restitution(NormalModel normal, double e, bool no_attraction) {
  if (!(e > 0.0 && e <= 1.0))
    throw Error(fmt::format("restitution = {} is outside (0, 1]", e), "granular.restitution");
  if (normal == NormalModel::hkk) return 0.0;
  if (e == 1.0) return 0.0;
  const double log_e = std::log(e);
  const double pi2 = std::numbers::pi * std::numbers::pi;
  if (!no_attraction) {
    if (normal == NormalModel::hooke) return 2.0 * (-log_e / std::sqrt(pi2 + log_e * log_e));
    return -2.0 * std::sqrt(5.0 / 6.0) * (log_e / std::sqrt(log_e * log_e + pi2));
  }
  static std::mutex mutex;
  static std::map<std::tuple<int, double>, double> memo;
  const auto key = std::make_tuple(static_cast<int>(normal), e);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
  }
  // e(D) falls monotonically from 1 (D = 0) towards 0: bracket, then bisect to round-off.
  double lo = 0.0, hi = 1.0;
  while (restitution_for_normal_damping(normal, hi, true) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6)
      throw Error(fmt::format("restitution = {} needs a damping beyond any stable step", e),
                  "granular.restitution", "use a restitution of at least 1e-6");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_normal_damping(normal, mid, true) > e ? lo : hi) = mid;
  }
  const double damping = 0.5 * (lo + hi);
  std::lock_guard<std::mutex> lock(mutex);
  memo.emplace(key, damping);
  return damping;
}

}  // namespace mesopart
