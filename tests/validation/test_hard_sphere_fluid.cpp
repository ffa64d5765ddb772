// The hard-sphere fluid by event-driven MD (HardSphereMD) against the literature
// (../shared/REFERENCES.md): the equation of state Z = PV/(NkT) from the collision virial
// against Carnahan-Starling at eta = 0.2 .. 0.45, the collision rate against the same contact
// value g(sigma) (Z - 1 = Gamma sigma sqrt(pi m / kT) / 6, exact for hard spheres), the
// self-diffusion coefficient against Speedy's fit, and a long dense run (phi = 0.45) that must
// conserve energy and momentum to round-off without any overlap; a binary mixture against BMCSL.
// Unit diameter, mass, kT.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "mesopart/events/hard_sphere_md.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"
#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

/// n unit spheres at packing fraction phi, Maxwell-Boltzmann at kT = 1: random insertion up to
/// 0.30, Lubachevsky-Stillinger growth beyond, then 20 collisions per sphere to forget the
/// preparation.
HardSphereMD hard_sphere_fluid(std::size_t n, double phi, std::uint64_t seed) {
  System s;
  s.box = Box::cube(box_length_for_packing_fraction(n, 0.125, phi));
  const double insert_phi = std::min(phi, 0.30);
  insert_random(s, n, RadiusDistribution::mono(0.5 * std::cbrt(insert_phi / phi)), 0,
                ParticleMass::fixed(1.0), seed);
  assign_maxwell_boltzmann(s.particles, 1.0, seed, 3);
  HardSphereMD md(s);
  if (phi > insert_phi)
    md.compress({.target_packing_fraction = phi, .kT = 1.0, .diameter_growth_rate = 0.1});
  md.run_collisions(20 * n);
  md.reset_statistics();
  return md;
}

double carnahan_starling(double eta) {
  return (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
}

TEST(HardSphereFluid, EquationOfStateMatchesCarnahanStarling) {
  // N = 1000; 25 blocks of 40,000 collisions (40 per sphere, far longer than the virial's
  // correlation time) per density. Measured (this machine, 2026-12): see the printed table.
  // CS itself lies ~0.3% below the exact Z at 0.3-0.4, so 1% leaves room for that, the O(1/N)
  // finite-size shift and 3 standard errors, which are asserted to be below 0.5% of Z.
  // Measured (engine in cell order, 2026-12-12): eta 0.20 Z = 2.4095(13) (CS 2.4062, +0.13%),
  // 0.30 3.9807(30) (3.9738, +0.17%), 0.40 6.9375(61) (6.9259, +0.17%), 0.45 9.4090(101)
  // (9.3847, +0.26%).
  constexpr std::size_t n = 1000;
  constexpr int blocks = 25;
  constexpr std::uint64_t per_block = 40'000;
  for (const double eta : {0.2, 0.3, 0.4, 0.45}) {
    HardSphereMD md = hard_sphere_fluid(n, eta, 100 + static_cast<std::uint64_t>(eta * 100));
    const double kT = md.temperature();
    std::vector<double> z_blocks, rate_blocks;
    double virial = 0.0, duration = 0.0;
    std::uint64_t collisions = 0;
    for (int b = 0; b < blocks; ++b) {
      md.run_collisions(per_block);
      z_blocks.push_back(md.compressibility_factor());
      rate_blocks.push_back(md.collision_rate());
      virial += md.collision_virial_sum();
      duration += md.observation_time();
      collisions += md.collisions();
      md.reset_statistics();
    }
    EXPECT_NEAR(md.temperature(), kT, 1e-10 * kT);  // NVE: exactly conserved
    const double z = 1.0 + virial / (3.0 * n * kT * duration);
    const double rate = 2.0 * static_cast<double>(collisions) / (n * duration);
    const BlockAverage z_err = block_average(z_blocks, blocks);
    const BlockAverage rate_err = block_average(rate_blocks, blocks);
    const double z_cs = carnahan_starling(eta);
    // Enskog: Z - 1 = (2 pi / 3) rho sigma^3 g(sigma), Gamma = 4 rho sigma^2 g sqrt(pi kT / m).
    const double z_from_rate = 1.0 + rate * std::sqrt(std::numbers::pi / kT) / 6.0;
    fmt::print(
        "eta {:.2f}: Z = {:.4f} +- {:.4f} (CS {:.4f}, {:+.2f}%); collision rate {:.3f} +- "
        "{:.3f} per sphere per time -> Z {:.4f}\n",
        eta, z, z_err.standard_error, z_cs, 100 * (z / z_cs - 1), rate, rate_err.standard_error,
        z_from_rate);
    EXPECT_LT(3 * z_err.standard_error, 0.005 * z) << "eta " << eta << ": run longer";
    EXPECT_NEAR(z, z_cs, 0.01 * z_cs) << "eta " << eta;
    EXPECT_NEAR(z_from_rate, z, 0.005 * z) << "eta " << eta;
    md.check_no_overlaps();
  }
}

/// BMCSL (Boublik; Mansoori, Carnahan, Starling & Leland) compressibility factor of a mixture
/// with number fractions x_i and diameters sigma_i at number density rho.
double bmcsl(double rho, const std::vector<double>& x, const std::vector<double>& sigma) {
  std::array<double, 4> xi{};
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < x.size(); ++i)
      xi[k] += std::numbers::pi / 6 * rho * x[i] * std::pow(sigma[i], k);
  const double g = 1 - xi[3];
  const double beta_p =
      6 / std::numbers::pi *
      (xi[0] / g + 3 * xi[1] * xi[2] / (g * g) + (3 - xi[3]) * xi[2] * xi[2] * xi[2] / (g * g * g));
  return beta_p / rho;
}

TEST(HardSphereFluid, BinaryMixtureEquationOfStateMatchesBmcsl) {
  // Diameters 1 and 0.5, equal numbers, N = 1000, total packing fraction 0.30 and 0.40; 20
  // blocks of 40,000 collisions. BMCSL is within a few tenths of a percent of simulations of
  // such moderate size ratios (Jackson, Rowlinson & van Swol, J. Phys. Chem. 91, 4907, 1987;
  // Barosova et al., Mol. Phys. 87, 423, 1996), a little low like CS, so 1% holds that, the
  // O(1/N) shift and 3 standard errors (asserted below 0.5% of Z). Measured (2026-12-12):
  // eta 0.30 Z = 3.5121(43) (BMCSL 3.5058, +0.18%), 0.40 5.9501(78) (5.9305, +0.33%).
  constexpr std::size_t n = 1000;
  constexpr int blocks = 20;
  for (const double eta : {0.3, 0.4}) {
    const RadiusDistribution sizes = RadiusDistribution::bidisperse(0.25, 0.5, 0.5);
    System s;
    s.box = Box::cube(box_length_for_packing_fraction(n, sizes.mean_radius_cubed(), eta));
    const double shrink = std::cbrt(0.25 / eta);
    insert_random(s, n, RadiusDistribution::bidisperse(0.25 * shrink, 0.5 * shrink, 0.5), 0,
                  ParticleMass::fixed(1.0), 11);
    assign_maxwell_boltzmann(s.particles, 1.0, 11, 3);
    HardSphereMD md(s);
    md.compress({.target_packing_fraction = eta, .kT = 1.0, .diameter_growth_rate = 0.1});
    md.run_collisions(20 * n);
    md.reset_statistics();
    const double kT = md.temperature();
    std::vector<double> z_blocks;
    double virial = 0.0, duration = 0.0;
    for (int b = 0; b < blocks; ++b) {
      md.run_collisions(40'000);
      z_blocks.push_back(md.compressibility_factor());
      virial += md.collision_virial_sum();
      duration += md.observation_time();
      md.reset_statistics();
    }
    const double z = 1.0 + virial / (3.0 * n * kT * duration);
    const BlockAverage z_err = block_average(z_blocks, blocks);
    const double rho = static_cast<double>(n) / md.box().volume();
    const double z_bmcsl = bmcsl(rho, {0.5, 0.5}, {0.5, 1.0});
    fmt::print("binary mixture 1:0.5, eta {:.2f}: Z = {:.4f} +- {:.4f} (BMCSL {:.4f}, {:+.2f}%)\n",
               eta, z, z_err.standard_error, z_bmcsl, 100 * (z / z_bmcsl - 1));
    EXPECT_NEAR(md.packing_fraction(), eta, 1e-12);
    EXPECT_LT(3 * z_err.standard_error, 0.005 * z) << "eta " << eta << ": run longer";
    EXPECT_NEAR(z, z_bmcsl, 0.01 * z_bmcsl) << "eta " << eta;
    md.check_no_overlaps();
  }
}

TEST(HardSphereFluid, SelfDiffusionMatchesSpeedyAtNOf500AtTwoPackingFractions) {
  // Speedy's fit represents N ~ 500 systems, not N -> infinity: Heyes et al. (Mol. Phys. 2007,
  // "Transport coefficients of hard sphere fluids") found D to grow with N, most at phi ~ 0.3,
  // and Speedy's formula to fit their N ~ 500 data well. So the comparison is made at N = 500
  // WITHOUT a finite-size correction. For information the Yeh-Hummer estimate of the infinite
  // system, D_inf = D_N + 2.837 kT / (6 pi eta_s L), is printed, with the Enskog shear viscosity
  // eta_s / eta_0 = 1/g + 0.8 (4 phi) + 0.761 (4 phi)^2 g, eta_0 = (5/16) sqrt(m kT / pi) /
  // sigma^2, g = (1 - phi/2)/(1 - phi)^3 (we have no measured viscosity). Measured at N = 500:
  // phi = 0.30: D = 0.1855(24), Speedy 0.1825 (+1.7%); phi = 0.40: 0.0804(7), Speedy 0.0788
  // (+2.1%) (before the engine kept its particles in cell order, a round-off-level change of
  // the trajectories: 0.1834(19) and 0.0787(5), so the spread is statistical). At
  // N = 1000, phi = 0.30 gave 0.1883(18): +0.0049, Yeh-Hummer with Enskog eta_s predicts +0.0045.
  // D from the Einstein fit of the MSD (all time origins, drift removed) over lags 2..12 in each
  // of 5 independent stretches of t = 40; the error is the spread of the 5. Tolerance 5%:
  // Speedy's fit is approximate (a few %) plus ~2 standard errors (asserted below 1.5%).
  constexpr std::size_t n = 500;
  for (const double phi : {0.30, 0.40}) {
    HardSphereMD md = hard_sphere_fluid(n, phi, 71 + static_cast<std::uint64_t>(100 * phi));
    const double kT = md.temperature();
    const double rho = 6.0 * phi / std::numbers::pi;
    const double length = md.box().length(0);

    std::vector<double> d_blocks;
    for (int segment = 0; segment < 5; ++segment) {
      MsdAccumulator msd(MsdOrigins::all, /*remove_drift=*/true);
      const double t0 = md.time();
      for (int frame = 0; frame <= 80; ++frame) {
        md.run_until(t0 + 0.5 * frame);
        const auto u = md.unwrapped_positions();
        msd.add_frame(md.time(), md.tags(), u);
      }
      const auto points = msd.results();
      d_blocks.push_back(fit_diffusion(points, 2.0, 12.0).diffusion);
    }
    const BlockAverage d_n = block_average(d_blocks, 5);

    const double d0 = 3.0 / 8.0 * std::sqrt(kT / std::numbers::pi);
    const double d_speedy =
        d0 / rho * (1 - rho / 1.09) * (1 + rho * rho * (0.40 - 0.83 * rho * rho));
    const double g = (1 - phi / 2) / std::pow(1 - phi, 3);
    const double eta0 = 5.0 / 16.0 * std::sqrt(kT / std::numbers::pi);
    const double eta_s = eta0 * (1 / g + 0.8 * 4 * phi + 0.761 * 16 * phi * phi * g);
    const double correction = 2.837297 * kT / (6 * std::numbers::pi * eta_s * length);
    fmt::print(
        "phi {:.2f}, N {}: D = {:.4f} +- {:.4f}; Speedy {:.4f} ({:+.1f}%); Yeh-Hummer "
        "estimate of N -> inf: +{:.4f} (Enskog eta_s {:.3f}) -> {:.4f}\n",
        phi, n, d_n.mean, d_n.standard_error, d_speedy, 100 * (d_n.mean / d_speedy - 1), correction,
        eta_s, d_n.mean + correction);
    EXPECT_LT(d_n.standard_error, 0.015 * d_n.mean);
    EXPECT_NEAR(d_n.mean, d_speedy, 0.05 * d_speedy);
    md.check_no_overlaps();
  }
}

TEST(HardSphereFluid, DenseFluidRunsAMillionCollisionsConservingEnergyAndMomentum) {
  // phi = 0.45, N = 500: 10^6 collisions (2000 per sphere).
  HardSphereMD md = hard_sphere_fluid(500, 0.45, 5);
  const double e0 = md.kinetic_energy();
  const double p_scale = std::sqrt(2 * e0 * 500);  // sum |m v|, roughly
  md.run_collisions(1'000'000);
  md.check_no_overlaps();
  const double drift = md.kinetic_energy() / e0 - 1;
  fmt::print(
      "10^6 collisions at phi 0.45: relative energy drift {:.2e}, |P| / sum|p| {:.2e}, "
      "t = {:.1f}, {} cell crossings\n",
      drift, norm(md.momentum()) / p_scale, md.observation_time(), md.cell_crossings());
  EXPECT_LT(std::abs(drift), 1e-11);
  EXPECT_LT(norm(md.momentum()), 1e-10 * p_scale);
  EXPECT_NEAR(md.packing_fraction(), 0.45, 1e-14);
}

}  // namespace
