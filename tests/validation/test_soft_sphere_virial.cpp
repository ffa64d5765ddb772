// Low-density limit of the soft-sphere equation of state, U = eps (sigma/r)^n at kT = eps:
//   (Z - 1)/rho = B2 + B3 rho + O(rho^2),  B2 = (2 pi / 3) sigma^3 Gamma(1 - 3/n).
// The B3 term is subtracted with the HARD-SPHERE value B3 = (5/8) B2^2 (an approximation: a
// numerical quadrature of the soft-sphere B3 at kT = eps gives 0.576 B2^2 for n = 12 and
// 0.623 B2^2 for n = 50, so the approximation leaves -0.13 rho and -0.004 rho relative to B2),
// and B4 is left in (hard-sphere estimate +0.29 B2^2 rho^2 relative). At the densities below,
// those leftovers are -0.26% + 0.08% (n = 12, rho = 0.02) and -0.01% + 0.12% (n = 50,
// rho = 0.03): small against the 1% tolerance.
//
// Z - 1 is taken from the virial alone, W / (3 N kT) with W = trace of sum r_ij f_ij^T: the
// kinetic term is exactly 1 in the thermodynamic limit, and the thermo pressure's kinetic part
// (all 3N degrees of freedom over a T of 3N - 3) would add a -1/N bias (about -0.5% of Z - 1 here).
//
// Statistics (measured): the block errors (20 blocks of the NVE series) agree with those from
// 10 to 160 blocks within the scatter of an error estimate (n = 12: 0.20-0.24%, n = 50:
// 0.25-0.39%); six independent seeds of the n = 12 case run for t = 100 scattered by 0.67%
// against a mean block error of 0.55% (chi^2 = 10 for 6: not significant), with a mean of
// +0.04 +- 0.27%. The error of (Z - 1)/rho falls as 1/sqrt(rho N t) (0.55% at rho N t = 8000
// for n = 12, 0.46% at 9600 for n = 50); the runs below measure 0.21% (n = 12) and 0.32%
// (n = 50), so the 1% tolerance is 4.7 and 3.1 standard errors. The tolerance used is
// max(1%, 3 standard errors), which is 1% for both.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/simulation/observer.hpp"
#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

/// Records W/3 = trace(sum r_ij f_ij^T)/3 and the kinetic temperature on its schedule, from
/// the step's own force evaluation (needs_virial makes the run compute the virial then).
class VirialRecorder final : public Observer {
 public:
  explicit VirialRecorder(std::uint64_t every) : Observer(every) {}
  std::string name() const override { return "virial_recorder"; }
  bool needs_virial() const override { return true; }
  void observe(const Simulation& sim) override {
    virial_over_3.push_back(sim.last_tally().virial.trace() / 3.0);
    temperature.push_back(sim.thermo().temperature);
  }
  std::vector<double> virial_over_3, temperature;
};

struct LowDensityCase {
  double n;                    // exponent
  double density;              // rho sigma^3
  double cutoff;               // r_c: changes B2 by -0.027% (n = 12), 4e-9 (n = 50)
  double dt;                   // n = 12: 0.0025 agreed within 1 sigma; n = 50: 0.002, 0.001 too
  double sample_time;          // NVE sampling after 10 time units of Berendsen at kT = 1
  std::uint64_t sample_every;  // steps between virial samples: ~0.02-0.05, shorter than a
                               // collision, or the sampling itself adds noise
};

/// B2 of the potential the simulation actually has, U(r) - U(r_c) inside r_c and 0 beyond:
/// -2 pi int_0^rc (exp(-U_s) - 1) r^2 dr (midpoint rule, 2e5 points; the integrand vanishes
/// as r -> 0 faster than any power).
double b2_truncated_shifted(double n, double rc) {
  const int points = 200000;
  const double h = rc / points, shift = std::pow(rc, -n);
  double sum = 0.0;
  for (int k = 0; k < points; ++k) {
    const double r = (k + 0.5) * h;
    sum += std::expm1(-(std::pow(r, -n) - shift)) * r * r;
  }
  return -2.0 * M_PI * sum * h;
}

void check_second_virial(const LowDensityCase& c, std::uint64_t seed) {
  const std::size_t count = 4000;
  const double b2 = (2.0 * M_PI / 3.0) * std::tgamma(1.0 - 3.0 / c.n);
  const double b3_hard_sphere = 0.625 * b2 * b2;
  // The simulated (cut and shifted) potential has nearly the same B2.
  EXPECT_NEAR(b2_truncated_shifted(c.n, c.cutoff), b2, 5e-4 * b2);

  auto sim = make_sim(fluid(count, c.density, 1.0, seed), c.dt, c.n, c.cutoff, 0.4);
  // Equilibrate at kT = 1 (the fcc start has no close pairs; free flight over 10 time units,
  // ~16 sigma, mixes it completely), then sample NVE.
  sim->set_integrator(std::make_unique<Berendsen>(1.0, 0.1));
  sim->run(static_cast<std::uint64_t>(10.0 / c.dt));
  sim->set_integrator(std::make_unique<VelocityVerlet>());

  const auto total_energy = [&] {
    return sim->compute_forces({true, false}).energy + kinetic_energy(sim->system().particles);
  };
  const double energy_start = total_energy();
  auto recorder = std::make_unique<VirialRecorder>(c.sample_every);
  const VirialRecorder& samples = *recorder;
  sim->add_observer(std::move(recorder));
  sim->run(static_cast<std::uint64_t>(c.sample_time / c.dt), false);
  // The time step is small enough that NVE keeps the energy (measured: |drift| ~ 1e-6 kT per
  // particle over the run).
  const double drift_per_particle = (total_energy() - energy_start) / static_cast<double>(count);
  EXPECT_LT(std::abs(drift_per_particle), 1e-4);
  const std::vector<double>& virial_z = samples.virial_over_3;
  const std::vector<double>& temperatures = samples.temperature;
  const BlockAverage T = block_average(temperatures, 20);
  BlockAverage w = block_average(virial_z, 20);
  const double to_b2 = 1.0 / (static_cast<double>(count) * T.mean * c.density);
  const double estimate = w.mean * to_b2 - b3_hard_sphere * c.density;
  const double standard_error = w.standard_error * to_b2;
  const double tolerance = std::max(0.01 * b2, 3.0 * standard_error);
  fmt::print(
      "n = {}: (Z-1)/rho - B3_HS rho = {:.5f} +- {:.5f} ({:.2f}%), B2 = {:.5f}, "
      "deviation {:+.2f}%, tolerance {:.2f}%; <kT> = {:.4f}; energy drift {:.1e}\n",
      c.n, estimate, standard_error, 100 * standard_error / b2, b2, 100 * (estimate / b2 - 1),
      100 * tolerance / b2, T.mean, drift_per_particle);
  std::string other_blocks;
  for (int blocks : {5, 10, 40, 80, 160})
    other_blocks += fmt::format(" {}: {:.2f}%", blocks,
                                100 * block_average(virial_z, blocks).standard_error * to_b2 / b2);
  fmt::print("  standard error with other block counts:{}\n", other_blocks);
  EXPECT_NEAR(estimate, b2, tolerance);
  // NVE at low density stays at the thermostat's temperature (B2 ~ kT^(-3/n) would move by
  // less than 0.03% for the measured mean).
  EXPECT_NEAR(T.mean, 1.0, 0.005);
}

// ~0.25% statistical error; about 25 s on 2 free cores.
TEST(SoftSphereLowDensity, SecondVirialCoefficientN12) {
  check_second_virial({12, 0.02, 2.5, 0.005, 500.0, 10}, 61);
}

// ~0.3% statistical error; about 15 s on 2 free cores.
TEST(SoftSphereLowDensity, SecondVirialCoefficientN50) {
  check_second_virial({50, 0.03, 1.5, 0.004, 400.0, 5}, 62);
}

}  // namespace
