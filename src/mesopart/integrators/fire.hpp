// FIRE energy minimisation (Bitzek, Koskinen, Gaehler, Moseler, Gumbsch, PRL 97, 170201,
// 2006): damped dynamics whose velocity is steered towards the force, with an adaptive time
// step. Used to remove overlaps from random initial packings and to find inherent structures.
#pragma once
#include <cstddef>
#include <functional>

#include "mesopart/particles/system.hpp"

namespace mesopart {

struct FireOptions {
  double dt0 = 0.005;              ///< initial time step
  double dt_max = 0.0;             ///< largest time step; 0 means 10 * dt0
  double force_tolerance = 1e-6;   ///< converged when max_i |f_i| < this
  std::size_t max_steps = 100000;  ///< force evaluations after the first
  double max_step_length = 0.1;    ///< cap on any particle's displacement in one step
  int n_min = 5;                   ///< steps with P = F.v > 0 before dt may grow
  double f_inc = 1.1;              ///< dt growth factor
  double f_dec = 0.5;              ///< dt shrink factor when P <= 0
  double alpha_start = 0.1;        ///< initial velocity-mixing parameter
  double f_alpha = 0.99;           ///< alpha decay factor
};

struct FireResult {
  std::size_t steps = 0;   ///< steps taken (each one force evaluation)
  double energy = 0.0;     ///< potential energy at the final positions
  double max_force = 0.0;  ///< max_i |f_i| at the final positions
  bool converged = false;  ///< max_force < force_tolerance
};

/// Minimises the potential energy returned by `compute_forces` over the positions of the
/// locals. The callback must fill system.particles.f for the locals (ghosts, neighbour lists
/// and wrapping are its business) and return the potential energy. FIRE moves only the locals'
/// x, uses v as its velocity (zeroed at the start and at the end) and honours the masses.
/// Each step: P = F.v; if P > 0, v <- (1 - alpha) v + alpha |v| F/|F| and, after more than
/// n_min such steps in a row, dt <- min(f_inc dt, dt_max), alpha <- f_alpha alpha; if P <= 0,
/// v <- 0, dt <- f_dec dt, alpha <- alpha_start. Then v += dt F/m, x += dt v (scaled down so
/// no particle moves more than max_step_length). Reaching max_steps returns converged=false;
/// a non-finite force or energy throws Error naming the particle.
FireResult minimize_fire(System& system, const std::function<double(System&)>& compute_forces,
                         const FireOptions& options);

}  // namespace mesopart
