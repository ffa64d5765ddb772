// Every pair kernel: force = -dU/dr by central differences, energy shift continuity,
// and the known closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/kernels/lennard_jones.hpp"

using namespace mesopart;

namespace {

template <class Kernel>
void expect_force_is_minus_gradient(const typename Kernel::Params& p, double r_lo, double r_hi) {
  for (int k = 0; k <= 40; ++k) {
    const double r = r_lo + (r_hi - r_lo) * k / 40.0;
    const double h = 1e-6 * r;
    double fr, e, fr_p, e_p, fr_m, e_m;
    ASSERT_TRUE(Kernel::evaluate(r * r, p, fr, e));
    ASSERT_TRUE(Kernel::evaluate((r + h) * (r + h), p, fr_p, e_p));
    ASSERT_TRUE(Kernel::evaluate((r - h) * (r - h), p, fr_m, e_m));
    const double numeric = -(e_p - e_m) / (2 * h);
    const double analytic = fr * r;  // F(r) = (F/r) r
    EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::abs(analytic))) << "r = " << r;
  }
}

TEST(InversePower, ForceIsMinusGradient) {
  for (double n : {12.0, 25.0, 50.0, 7.5, 13.0})
    expect_force_is_minus_gradient<InversePower>(InversePower::make(1.3, 1.1, n, 1.65), 0.9,
                                                 1.6);
}

TEST(InversePower, ClosedFormAndShift) {
  const auto p = InversePower::make(2.0, 1.0, 50, 1.5, true);
  double fr, e;
  ASSERT_TRUE(InversePower::evaluate(1.0, p, fr, e));
  EXPECT_NEAR(e, 2.0 - 2.0 * std::pow(1 / 1.5, 50), 1e-14);
  EXPECT_NEAR(fr, 100.0, 1e-12);  // n eps (s/r)^n / r^2 at r = 1
  ASSERT_TRUE(InversePower::evaluate(1.5 * 1.5 * (1 - 1e-12), p, fr, e));
  EXPECT_NEAR(e, 0.0, 1e-15);  // continuous at the cut-off
  EXPECT_FALSE(InversePower::evaluate(1.5 * 1.5, p, fr, e));
  // Integer fast path equals pow().
  const auto q = InversePower::make(1.0, 1.0, 50, 3.0, false);
  ASSERT_TRUE(InversePower::evaluate(1.21, q, fr, e));
  EXPECT_NEAR(e / std::pow(1.0 / 1.1, 50), 1.0, 1e-13);
}

TEST(LennardJones, ForceIsMinusGradientAndMinimum) {
  const auto p = LennardJones::make(1.5, 0.9, 2.5, true);
  expect_force_is_minus_gradient<LennardJones>(p, 0.8, 2.4);
  double fr, e;
  const double rmin = std::pow(2.0, 1.0 / 6.0) * 0.9;
  ASSERT_TRUE(LennardJones::evaluate(rmin * rmin, p, fr, e));
  EXPECT_NEAR(fr, 0.0, 1e-12);
  EXPECT_NEAR(e + p.shift, -1.5, 1e-12);
}

TEST(Wca, PurelyRepulsiveAndZeroAtCutoff) {
  const auto p = WeeksChandlerAndersen::make_wca(1.0, 1.0);
  expect_force_is_minus_gradient<WeeksChandlerAndersen>(p, 0.85, 1.12);
  double fr, e;
  for (double r = 0.9; r < p.rcut; r += 0.01) {
    ASSERT_TRUE(WeeksChandlerAndersen::evaluate(r * r, p, fr, e));
    EXPECT_GE(fr, 0.0);
    EXPECT_GE(e, 0.0);
  }
  ASSERT_TRUE(WeeksChandlerAndersen::evaluate(p.rcut2 * (1 - 1e-12), p, fr, e));
  EXPECT_NEAR(e, 0.0, 1e-10);
}

}  // namespace
