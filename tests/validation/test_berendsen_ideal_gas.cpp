// Berendsen weak coupling on an ideal gas (a Simulation with no interaction at all): without
// forces velocity Verlet leaves the kinetic energy alone, so the thermostat alone acts and the
// discrete map T_{n+1} - T0 = (1 - dt/tau)(T_n - T0) holds exactly. The fitted relaxation
// time of ln|T - T0| vs t must be tau (to 2%) and the discrete value -dt/ln(1 - dt/tau).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "mesopart/analysis/linear_fit.hpp"
#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

TEST(BerendsenIdealGas, RelaxesExponentiallyWithTimeConstantTau) {
  const double dt = 0.001, tau = 0.1, target_kT = 1.0, start_kT = 2.0;
  auto sim = make_free_sim(ideal_gas(1000, 12.0, start_kT, 21), dt);
  sim->set_integrator(std::make_unique<Berendsen>(target_kT, tau));
  sim->setup();
  const int constrained = sim->system().constrained_dof;
  ASSERT_NEAR(temperature(sim->system().particles, constrained), start_kT, 1e-12);

  // Sample ln|T - T0| over five relaxation times (|T - T0| falls from 1 to ~7e-3, far above
  // round-off, so every point is exact to ~1e-13 and the fit is limited only by the map).
  std::vector<double> t, log_excess;
  const int steps = static_cast<int>(5 * tau / dt);
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) sim->run(1, false);
    const double T = temperature(sim->system().particles, constrained);
    t.push_back(sim->system().time);
    log_excess.push_back(std::log(std::abs(T - target_kT)));
  }
  const LineFit fit = fit_line(t, log_excess);
  const double fitted_tau = -1.0 / fit.slope;
  // The exact discrete map gives ln|T_n - T0| = n ln(1 - dt/tau): a straight line, with a
  // time constant 0.5% below tau at dt/tau = 0.01.
  const double discrete_tau = -dt / std::log1p(-dt / tau);
  fmt::print("fitted tau = {:.9f} (discrete map {:.9f}, nominal {})\n", fitted_tau, discrete_tau,
             tau);
  EXPECT_NEAR(fitted_tau, tau, 0.02 * tau);
  EXPECT_NEAR(fitted_tau, discrete_tau, 1e-9 * tau);
  EXPECT_NEAR(fit.intercept, 0.0, 1e-9);  // |T(0) - T0| = 1
  // And it settles at T0 (the map is a contraction; 20 tau leaves ~2e-9 of the offset).
  sim->run(static_cast<std::uint64_t>(15 * tau / dt), false);
  EXPECT_NEAR(temperature(sim->system().particles, constrained), target_kT, 1e-8);
}

}  // namespace
