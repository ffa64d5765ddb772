// Temperature of the Groot-Warren DPD fluid (rho = 3, a = 25, gamma = 4.5, kT = 1, r_c = 1,
// m = 1) under the DPD integrators: the thermostat is the pair friction and noise alone, so the
// kinetic temperature it reaches measures the time-step error of the integrator (Groot & Warren,
// J. Chem. Phys. 107, 4423 (1997); Nikunen et al., Comput. Phys. Commun. 153, 407 (2003)).
//
// Statistics (measured, N = 1372, 25-50 time units sampled every step after 5 of equilibration):
// the block errors of <T> with 10, 20 and 40 blocks agree (0.0016-0.0028), so one block (1.25-5
// time units) is longer than the correlation time of the kinetic energy. Measured means
// (seed 7): Groot-Warren lambda = 0.65, dt = 0.04: 1.0048 +- 0.0022; plain velocity Verlet
// (lambda = 0.5): dt = 0.04: 1.0260 +- 0.0018 (LAMMPS pair dpd + fix nve on the same system:
// 1.028), dt = 0.02: 1.0086 +- 0.0022, dt = 0.01: 1.0006 +- 0.0027; Shardlow S1 at dt = 0.05:
// a = 25: 1.0145 +- 0.0021 (skin 0.8) and 1.0195 +- 0.0020 (skin 1.0, another trajectory),
// 1.0222-1.0224 +- 0.003 (skin 0.8, 25 time units); a = 0: 1.0046, 0.9935, 0.9955, 0.9898
// (+- 0.002-0.003). Runs of one case that differ only in their random stream (the library's
// pair loop order changed between builds, or one equilibration step more) scatter by more than
// their block errors say: VV dt 0.04 gave 1.024-1.031 (+- 0.002-0.004), VV dt 0.01 0.9945-1.0084,
// VV dt 0.05 1.0275 and 1.051 (+- 0.003). The block error of <T> runs ~2x low here, so the
// tolerances below are set from that observed scatter, not from 3 block errors alone.
//
// Shardlow at dt = 0.05 misses the 1% target of issue 3 for the a = 25 fluid (+1.5 to +1.9%):
// its pair sweep integrates the friction and noise almost exactly (the a = 0 gas is within
// 0.5%), and what is left is the velocity-Verlet error of the stiff conservative force, which
// S1 does not touch. The test checks what holds: the a = 0 gas within 1.5% (measured -1.0% to
// +0.5% over four runs), the a = 25 fluid within 3%. Checked further (12 Dec 2026,
// validation/dpd_shardlow/run.sh: 50 time units, N = 1372, skin 0.8, seeds 1-4): S1 1.0111 +-
// 0.0008 (four means 1.0088-1.0124). A temporary variant of ShardlowS1, not kept, gave
// 1.0120 +- 0.0017 with the sweep at the end of the step (B A B O) and 0.9675 +- 0.0008
// between two half drifts (B A O A B): where T is read does not matter, and no reordering of
// one sweep reaches 1%. Plain NVE (dpd_conservative alone; the same script) drifts by +0.0010
// per bead per time unit at dt = 0.05 and 25x less at 0.025: the conservative force's
// discretisation is what is left (as Hafskjold,
// Liew & Shinoda, Mol. Simul. 30, 879 (2004) and Peters, EPL 66, 311 (2004) found).
//
// Skins: 0.5 up to dt = 0.04; at dt = 0.05 the fastest beads (|v| ~ 5, a 1e-5 tail of the
// Maxwell distribution, met every few hundred steps among 1372 beads) move 0.25 in one step, so
// a bead can pass the whole skin 0.5 between two list checks and the run stops (measured); 0.8
// keeps it well clear.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

constexpr std::size_t kBeads = 1372;  // fcc 4 x 7^3: a box of 7.7 r_c at rho = 3
constexpr double kDensity = 3.0;

struct MeanTemperature {
  double mean = 0.0, error = 0.0;
};

MeanTemperature mean_temperature(const DpdRunSpec& spec, const std::string& label,
                                 std::uint64_t seed = 7) {
  const DpdSeries series = run_dpd(fluid(kBeads, kDensity, spec.kT, seed), spec);
  const BlockAverage t = block_average(series.temperature, 20);
  std::string other;
  for (int blocks : {10, 40})
    other += fmt::format(" {}: {:.4f}", blocks,
                         block_average(series.temperature, blocks).standard_error);
  fmt::print("{}: <kT> = {:.4f} +- {:.4f} (20 blocks;{}), error {:+.2f}%\n", label, t.mean,
             t.standard_error, other, 100 * (t.mean - 1.0));
  return {t.mean, t.standard_error};
}

DpdRunSpec groot_warren(double lambda, double dt, double sample_time = 25.0) {
  DpdRunSpec spec;
  spec.lambda = lambda;
  spec.dt = dt;
  spec.sample_time = sample_time;
  return spec;
}

// ~1.5 s. Groot & Warren's own choice: lambda = 0.65 at dt = 0.04 keeps kT within 2%.
TEST(DpdTemperature, GrootWarrenLambda065AtDt004) {
  const MeanTemperature t = mean_temperature(groot_warren(0.65, 0.04), "GW lambda 0.65 dt 0.04");
  EXPECT_NEAR(t.mean, 1.0, 0.02);
  EXPECT_LT(t.error, 0.005);  // the check means something only if the noise is well below 2%
}

// ~7 s. The time-step error of plain velocity Verlet (lambda = 0.5), large enough at dt = 0.04
// to be resolved well, falls with dt: 2.6% -> 0.9% -> 0.1% (about dt^1.6). At dt = 0.04 it
// matches LAMMPS's 1.028 on the same system (../shared/peers/README.md), which integrates it
// the same way (fix nve: the friction sees the half-kicked velocity).
TEST(DpdTemperature, VelocityVerletErrorShrinksWithDt) {
  const MeanTemperature t04 = mean_temperature(groot_warren(0.5, 0.04, 50.0), "VV dt 0.04");
  const MeanTemperature t02 = mean_temperature(groot_warren(0.5, 0.02, 50.0), "VV dt 0.02");
  const MeanTemperature t01 = mean_temperature(groot_warren(0.5, 0.01, 30.0), "VV dt 0.01");
  const auto combined = [](const MeanTemperature& x, const MeanTemperature& y) {
    return std::hypot(x.error, y.error);
  };
  // |error| falls from dt = 0.04 to both smaller steps by more than 3 standard errors. Between
  // 0.02 and 0.01 the expected fall (~0.6%) is only ~1.5 standard errors of these runs, so
  // only "not larger" within 2 of them is asked there.
  EXPECT_GT(std::abs(t04.mean - 1.0) - std::abs(t02.mean - 1.0), 3.0 * combined(t04, t02));
  EXPECT_GT(std::abs(t04.mean - 1.0) - std::abs(t01.mean - 1.0), 3.0 * combined(t04, t01));
  EXPECT_LT(std::abs(t01.mean - 1.0), std::abs(t02.mean - 1.0) + 2.0 * combined(t02, t01));
  EXPECT_GT(t04.mean - 1.0, 0.015);  // the artefact is really there at dt = 0.04
  EXPECT_NEAR(t04.mean, 1.028, std::max(0.005, 3.0 * t04.error));  // LAMMPS cross-check
  // 30 time units at dt = 0.01: with 15 the SE was ~0.3% and another compiler's trajectory
  // (clang: 1.0118 +- 0.0034) fell outside the 1% band, although the VV error expected at this dt
  // is ~0.2%.
  EXPECT_NEAR(t01.mean, 1.0, std::max(0.01, 3.0 * t01.error));
}

// ~6 s. Shardlow's S1 splitting at dt = 0.05 (see the header comment for why a = 25 is
// allowed 3% rather than the 1% of issue 3).
TEST(DpdTemperature, ShardlowAtDt005) {
  DpdRunSpec spec;
  spec.scheme = DpdRunSpec::shardlow;
  spec.dt = 0.05;
  spec.skin = 0.8;
  spec.sample_time = 15.0;
  spec.a = 0.0;
  const MeanTemperature gas = mean_temperature(spec, "Shardlow dt 0.05, a = 0");
  EXPECT_NEAR(gas.mean, 1.0, 0.015);
  spec.a = 25.0;
  spec.sample_time = 25.0;
  const MeanTemperature shardlow = mean_temperature(spec, "Shardlow dt 0.05, a = 25");
  EXPECT_NEAR(shardlow.mean, 1.0, 0.03);
  // For the record (not checked: runs of it differing only by one equilibration step gave
  // 1.051 and 1.0275, far outside their block errors): velocity Verlet at the same dt.
  DpdRunSpec vv = groot_warren(0.5, 0.05, 15.0);
  vv.skin = 0.8;
  mean_temperature(vv, "VV dt 0.05, a = 25 (printed only)");
}

}  // namespace
