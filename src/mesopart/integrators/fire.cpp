#include "mesopart/integrators/fire.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"

namespace mesopart {

namespace {

const char* const kWhere = "FIRE minimiser";

void validate(const FireOptions& o) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(o.dt0)) throw Error(fmt::format("dt0 = {} must be positive", o.dt0), kWhere);
  if (!(o.dt_max == 0.0 || (positive(o.dt_max) && o.dt_max >= o.dt0)))
    throw Error(
        fmt::format("dt_max = {} must be 0 (meaning 10 dt0) or at least dt0 = {}", o.dt_max, o.dt0),
        kWhere);
  if (!positive(o.force_tolerance))
    throw Error(fmt::format("force_tolerance = {} must be positive", o.force_tolerance), kWhere);
  if (!positive(o.max_step_length))
    throw Error(fmt::format("max_step_length = {} must be positive", o.max_step_length), kWhere);
  if (o.n_min < 0) throw Error(fmt::format("n_min = {} must be >= 0", o.n_min), kWhere);
  if (!(o.f_inc >= 1.0)) throw Error(fmt::format("f_inc = {} must be >= 1", o.f_inc), kWhere);
  if (!(o.f_dec > 0.0 && o.f_dec < 1.0))
    throw Error(fmt::format("f_dec = {} must lie in (0, 1)", o.f_dec), kWhere);
  if (!(o.alpha_start > 0.0 && o.alpha_start < 1.0))
    throw Error(fmt::format("alpha_start = {} must lie in (0, 1)", o.alpha_start), kWhere);
  if (!(o.f_alpha > 0.0 && o.f_alpha <= 1.0))
    throw Error(fmt::format("f_alpha = {} must lie in (0, 1]", o.f_alpha), kWhere);
}

// Evaluates forces and returns (energy, max |f_i|); throws on a non-finite result.
std::pair<double, double> evaluate(System& system,
                                   const std::function<double(System&)>& compute_forces,
                                   std::size_t step) {
  const double energy = compute_forces(system);
  const ParticleData& p = system.particles;
  double max_f2 = 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const double f2 = norm2(p.f[i]);
    if (!std::isfinite(f2))
      throw Error(fmt::format("force on particle with tag {} is not finite at minimisation step {}",
                              p.tag[i], step),
                  kWhere, "check for particles sitting on top of each other");
    max_f2 = std::max(max_f2, f2);
  }
  if (!std::isfinite(energy))
    throw Error(
        fmt::format("potential energy {} is not finite at minimisation step {}", energy, step),
        kWhere);
  return {energy, std::sqrt(max_f2)};
}

}  // namespace

FireResult minimize_fire(System& system, const std::function<double(System&)>& compute_forces,
                         const FireOptions& options) {
  validate(options);
  ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.mass[i] > 0.0))
      throw Error(fmt::format("particle with tag {} has mass {}; FIRE needs positive masses",
                              p.tag[i], p.mass[i]),
                  kWhere);
  const double dt_max = options.dt_max > 0.0 ? options.dt_max : 10.0 * options.dt0;
  const bool parallel = n >= kParallelMinimum;

  std::fill(p.v.begin(), p.v.end(), Vec3{});
  double dt = options.dt0;
  double alpha = options.alpha_start;
  int steps_with_positive_power = 0;

  FireResult result;
  std::tie(result.energy, result.max_force) = evaluate(system, compute_forces, 0);
  while (result.max_force >= options.force_tolerance && result.steps < options.max_steps) {
    // The callback may rebuild ghosts, so the arrays are re-read through p every step.
    const double power = block_sum<double>(n, [&](std::size_t i) { return dot(p.f[i], p.v[i]); });
    const double v2 = block_sum<double>(n, [&](std::size_t i) { return norm2(p.v[i]); });
    if (power > 0.0) {
      const double f2 = block_sum<double>(n, [&](std::size_t i) { return norm2(p.f[i]); });
      const double steer = alpha * std::sqrt(v2 / f2);
#pragma omp parallel for schedule(static) if (parallel)
      for (std::size_t i = 0; i < n; ++i) p.v[i] = (1.0 - alpha) * p.v[i] + steer * p.f[i];
      if (++steps_with_positive_power > options.n_min) {
        dt = std::min(dt * options.f_inc, dt_max);
        alpha *= options.f_alpha;
      }
    } else if (v2 > 0.0) {
      // Moving uphill: stop, shorten the step and restart the steering. (v = 0 at the very
      // start is not uphill; that first step keeps dt0.)
      std::fill(p.v.begin(), p.v.begin() + static_cast<std::ptrdiff_t>(n), Vec3{});
      dt *= options.f_dec;
      alpha = options.alpha_start;
      steps_with_positive_power = 0;
    }

    // Semi-implicit Euler: kick, then drift with the new velocity.
    double max_v2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_v2) if (parallel)
    for (std::size_t i = 0; i < n; ++i) {
      p.v[i] += (dt / p.mass[i]) * p.f[i];
      max_v2 = std::max(max_v2, norm2(p.v[i]));
    }
    const double longest = dt * std::sqrt(max_v2);
    const double drift_dt =
        longest > options.max_step_length ? dt * (options.max_step_length / longest) : dt;
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t i = 0; i < n; ++i) p.x[i] += drift_dt * p.v[i];

    ++result.steps;
    std::tie(result.energy, result.max_force) = evaluate(system, compute_forces, result.steps);
  }
  result.converged = result.max_force < options.force_tolerance;
  std::fill(p.v.begin(), p.v.end(), Vec3{});
  return result;
}

}  // namespace mesopart
