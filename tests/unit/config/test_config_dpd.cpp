// The DPD input: pair styles "dpd", "dpd_thermostat" and "dpd_conservative" with their keys and
// the chi -> a_ij mapping, integrator styles "dpd_vv" and "shardlow", the [barostat] table, the
// refusal of velocity rescaling in a DPD run, and the end-of-run temperature check. Every
// error is checked by its message and its file:line:key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config_test_util.hpp"
#include "mesopart/integrators/barostat.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/shardlow.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/observers/dpd_temperature_check.hpp"

using namespace mesopart;
using namespace mesopart::config_test;

namespace {

// Two species at rho = 3 on a lattice; one "dpd" pair; Groot-Warren's integrator.
const std::string kGood = R"([system]
seed = 11

[[species]]
name = "A"

[[species]]
name = "B"

[particles]
source = "lattice"
lattice = "fcc"
count = 500
number_density = 3.0
species = ["A", "B"]
composition = [1, 1]
temperature = 1.0

[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0

[integrator]
style = "dpd_vv"
dt = 0.04

[run]
steps = 10
)";

/// `text` with the first `from` replaced by `to`.
std::string with(const std::string& from, const std::string& to, std::string text = kGood) {
  return replace_first(std::move(text), from, to);
}

const InteractionGroup& group(const RunConfig& config, std::size_t k = 0) {
  const auto* g =
      dynamic_cast<const InteractionGroup*>(config.simulation->interactions().at(k).get());
  EXPECT_NE(g, nullptr);
  return *g;
}

const PairInteraction<DpdConservative>& conservative(const Interaction& inter) {
  const auto* c = dynamic_cast<const PairInteraction<DpdConservative>*>(&inter);
  EXPECT_NE(c, nullptr) << inter.name();
  return *c;
}

const DpdThermostat& thermostat(const Interaction& inter) {
  const auto* t = dynamic_cast<const DpdThermostat*>(&inter);
  EXPECT_NE(t, nullptr) << inter.name();
  return *t;
}

const DpdTemperatureCheck* temperature_check(const Simulation& sim) {
  for (const auto& o : sim.observers())
    if (const auto* c = dynamic_cast<const DpdTemperatureCheck*>(o.get())) return c;
  return nullptr;
}

/// Builds `text`, which must fail; checks where and message.
void expect_error(const std::string& text, const std::string& where, const std::string& message) {
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), where);
  EXPECT_EQ(e.message(), message);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// pair style "dpd"

TEST(ConfigDpd, DpdStyleIsOneThermostatWithTheRepulsionFused) {
  const RunConfig config = build_input(kGood);
  ASSERT_EQ(config.simulation->interactions().size(), 1u);
  const InteractionGroup& g = group(config);
  EXPECT_EQ(g.name(), "dpd");
  ASSERT_EQ(g.parts().size(), 1u);
  const auto& c = thermostat(*g.parts()[0]);
  const auto& t = c;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      EXPECT_EQ(c.params()(a, b).a, 25.0);
      EXPECT_EQ(c.params()(a, b).rcut, 1.0);  // the default r_c
      EXPECT_EQ(t.params()(a, b).gamma, 4.5);
      EXPECT_EQ(t.params()(a, b).kT, 1.0);
      EXPECT_EQ(t.params()(a, b).rcut, 1.0);
      EXPECT_EQ(t.params()(a, b).exponent, 1.0);  // the default exponent
    }
  EXPECT_EQ(g.cutoff(0, 1), 1.0);
  EXPECT_TRUE(t.enabled());
}

TEST(ConfigDpd, CutoffExponentAndKTApplyToBothParts) {
  const std::string text = with("kT = 1.0", "kT = 1.5\ncutoff = 1.2\nexponent = 0.5");
  const RunConfig config = build_input(text);
  const InteractionGroup& g = group(config);
  EXPECT_EQ(thermostat(*g.parts()[0]).params()(0, 1).rcut, 1.2);
  const auto& t = thermostat(*g.parts()[0]);
  EXPECT_EQ(t.params()(0, 1).rcut, 1.2);
  EXPECT_EQ(t.params()(1, 1).exponent, 0.5);
  EXPECT_EQ(t.params()(0, 0).kT, 1.5);
  EXPECT_EQ(g.cutoff(1, 1), 1.2);
}

TEST(ConfigDpd, KTDefaultsToOne) {
  const RunConfig config = build_input(with("kT = 1.0\n", ""));
  EXPECT_EQ(thermostat(*group(config).parts()[0]).params()(0, 1).kT, 1.0);
}

TEST(ConfigDpd, CoeffSetsAAndGammaPerPair) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["B", "A"]
a = 40.0
gamma = 3.0
cutoff = 0.9
)";
  const RunConfig config = build_input(text);
  const InteractionGroup& g = group(config);
  const auto& c = thermostat(*g.parts()[0]);
  const auto& t = thermostat(*g.parts()[0]);
  EXPECT_EQ(c.params()(0, 1).a, 40.0);
  EXPECT_EQ(c.params()(1, 0).a, 40.0);
  EXPECT_EQ(c.params()(0, 0).a, 25.0);
  EXPECT_EQ(t.params()(0, 1).gamma, 3.0);
  EXPECT_EQ(t.params()(1, 1).gamma, 4.5);
  EXPECT_EQ(c.params()(0, 1).rcut, 0.9);
  EXPECT_EQ(t.params()(0, 1).rcut, 0.9);
  EXPECT_EQ(t.params()(0, 0).rcut, 1.0);
}

TEST(ConfigDpd, ChiMapsToAWithGrootWarrensFactor) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["A", "B"]
chi = 2.0
)";
  const RunConfig config = build_input(text);
  EXPECT_DOUBLE_EQ(thermostat(*group(config).parts()[0]).params()(0, 1).a, 25.0 + 3.27 * 2.0);
  EXPECT_DOUBLE_EQ(dpd_repulsion_from_chi(25.0, 1.0), 28.27);
}

TEST(ConfigDpd, ChiStartsFromTheMeanOfTheLikePairs) {
  const std::string text = with("a = 25.0\n", "") + R"(
[[pair.coeff]]
species = ["A", "A"]
a = 20.0

[[pair.coeff]]
species = ["B", "B"]
a = 30.0

[[pair.coeff]]
species = ["A", "B"]
chi = -1.0
)";
  const RunConfig config = build_input(text);
  const auto& c = thermostat(*group(config).parts()[0]);
  EXPECT_DOUBLE_EQ(c.params()(0, 1).a, 25.0 - 3.27);
  EXPECT_EQ(c.params()(0, 0).a, 20.0);
  EXPECT_EQ(c.params()(1, 1).a, 30.0);
}

TEST(ConfigDpd, CoeffWithBothAAndChiIsRefused) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["A", "B"]
a = 30.0
chi = 1.0
)";
  expect_error(text, at_line(text, "chi = 1.0", "pair[0].coeff[0].chi"),
               "pair[0].coeff[0] gives both a and chi: give one (a_ij = a_ii + 3.27 chi)");
}

TEST(ConfigDpd, ChiOnALikePairIsRefused) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["B", "B"]
chi = 1.0
)";
  expect_error(text, at_line(text, "chi = 1.0", "pair[0].coeff[0].chi"),
               "pair[0].coeff[0].chi is for unlike species pairs; (B, B) is a like pair");
}

TEST(ConfigDpd, ChiGivingANegativeAIsRefused) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["A", "B"]
chi = -10.0
)";
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "[[pair.coeff]]", "pair[0].coeff"));
  EXPECT_EQ(e.message(), "chi = -10 for species pair (A, B) gives a_ij = 25 + 3.27 chi = -7.7 < 0");
}

TEST(ConfigDpd, SpeciesPairWithoutAIsNamed) {
  const std::string text = with("a = 25.0\n", "") + R"(
[[pair.coeff]]
species = ["A", "A"]
a = 25.0

[[pair.coeff]]
species = ["B", "B"]
a = 25.0
)";
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "style = \"dpd\"", "pair[0].style"));
  EXPECT_EQ(e.message(), "pair[0] (style = \"dpd\") has no a (a_ij) for species pair (A, B)");
  EXPECT_NE(e.hint().find("species = [\"A\", \"B\"]"), std::string::npos) << e.hint();
}

TEST(ConfigDpd, ChiWithoutTheLikePairsAIsNamed) {
  const std::string text = with("a = 25.0\n", "") + R"(
[[pair.coeff]]
species = ["A", "B"]
chi = 1.0
)";
  expect_error(text, at_line(text, "style = \"dpd\"", "pair[0].style"),
               "pair[0] (style = \"dpd\") has no a (a_ij) for species pair (A, A)");
}

TEST(ConfigDpd, MissingGammaIsNamed) {
  const std::string text = with("gamma = 4.5\n", "");
  expect_error(text, at_line(text, "style = \"dpd\"", "pair[0].style"),
               "pair[0] (style = \"dpd\") has no gamma for species pair (A, A)");
}

TEST(ConfigDpd, NegativeGammaIsOutOfRange) {
  const std::string text = with("gamma = 4.5", "gamma = -1.0");
  expect_error(text, at_line(text, "gamma = -1.0", "pair[0].gamma"),
               "pair[0].gamma = -1 is out of range: must be >= 0");
}

TEST(ConfigDpd, NegativeGammaInACoeffIsOutOfRange) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["A", "B"]
gamma = -0.5
)";
  expect_error(text, at_line(text, "gamma = -0.5", "pair[0].coeff[0].gamma"),
               "pair[0].coeff[0].gamma = -0.5 is out of range: must be >= 0");
}

TEST(ConfigDpd, NegativeKTIsOutOfRange) {
  const std::string text = with("kT = 1.0", "kT = -0.1");
  expect_error(text, at_line(text, "kT = -0.1", "pair[0].kT"),
               "pair[0].kT = -0.1 is out of range: must be >= 0");
}

TEST(ConfigDpd, NonPositiveCutoffIsOutOfRange) {
  const std::string text = with("kT = 1.0", "kT = 1.0\ncutoff = 0.0");
  expect_error(text, at_line(text, "cutoff = 0.0", "pair[0].cutoff"),
               "pair[0].cutoff = 0 is out of range: must be > 0");
}

TEST(ConfigDpd, NegativeAIsOutOfRange) {
  const std::string text = with("a = 25.0", "a = -5.0");
  expect_error(text, at_line(text, "a = -5.0", "pair[0].a"),
               "pair[0].a = -5 is out of range: must be >= 0");
}

TEST(ConfigDpd, NegativeExponentIsOutOfRange) {
  const std::string text = with("kT = 1.0", "kT = 1.0\nexponent = -1.0");
  expect_error(text, at_line(text, "exponent = -1.0", "pair[0].exponent"),
               "pair[0].exponent = -1 is out of range: must be >= 0");
}

TEST(ConfigDpd, LennardJonesKeysAreRefusedWithTheReason) {
  const std::string text = with("a = 25.0", "a = 25.0\nepsilon = 1.0");
  expect_error(text, at_line(text, "epsilon = 1.0", "pair[0].epsilon"),
               "'pair[0].epsilon' is not allowed here: it is not used by style = \"dpd\"; style "
               "= \"dpd\" sets its strength with a");
  const std::string mixing = with("a = 25.0", "a = 25.0\nmixing = \"arithmetic\"");
  const Error e = caught([&] { build_input(mixing); });
  EXPECT_EQ(e.where(), at_line(mixing, "mixing", "pair[0].mixing"));
}

TEST(ConfigDpd, KTInACoeffIsRefused) {
  const std::string text = kGood + R"(
[[pair.coeff]]
species = ["A", "B"]
kT = 2.0
)";
  expect_error(text, at_line(text, "kT = 2.0", "pair[0].coeff[0].kT"),
               "'pair[0].coeff[0].kT' is not allowed here: one thermostat has one kT: give it in "
               "[[pair]] (pair[0])");
}

TEST(ConfigDpd, DpdKeysAreRefusedByOtherStyles) {
  const std::string lj = with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                              "style = \"lj\"\nepsilon = 1.0\nsigma = 0.8\ngamma = 4.5");
  expect_error(lj, at_line(lj, "gamma = 4.5", "pair[0].gamma"),
               "'pair[0].gamma' is not allowed here: it is not used by style = \"lj\"");
  const std::string kt = with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                              "style = \"lj\"\nepsilon = 1.0\nsigma = 0.8\nkT = 1.0");
  expect_error(kt, at_line(kt, "kT = 1.0", "pair[0].kT"),
               "'pair[0].kT' is not allowed here: it is used only by the DPD thermostat styles "
               "\"dpd\" and \"dpd_thermostat\", not by style = \"lj\"");
}

// ---------------------------------------------------------------------------------------------
// pair styles "dpd_thermostat" and "dpd_conservative"

TEST(ConfigDpd, ThermostatAloneOnTopOfSoftSpheres) {
  const std::string text = with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                                "style = \"inverse_power\"\nepsilon = 1.0\nsigma = 0.5\nn = "
                                "12\n\n[[pair]]\nstyle = \"dpd_thermostat\"\ngamma = 2.0\nkT = "
                                "1.0\ncutoff = 0.8\nexponent = 0.5");
  const RunConfig config = build_input(text);
  const auto& inters = config.simulation->interactions();
  ASSERT_EQ(inters.size(), 2u);
  EXPECT_NE(dynamic_cast<const PairInteraction<InversePower>*>(inters[0].get()), nullptr);
  const auto& t = thermostat(*inters[1]);
  EXPECT_EQ(t.params()(0, 1).gamma, 2.0);
  EXPECT_EQ(t.params()(0, 1).rcut, 0.8);
  EXPECT_EQ(t.params()(0, 1).exponent, 0.5);
  EXPECT_EQ(dpd_thermostats(inters).size(), 1u);
  EXPECT_NE(temperature_check(*config.simulation), nullptr);
}

TEST(ConfigDpd, ThermostatStyleRefusesA) {
  const std::string text = with("style = \"dpd\"", "style = \"dpd_thermostat\"");
  expect_error(text, at_line(text, "a = 25.0", "pair[0].a"),
               "'pair[0].a' is not allowed here: it is not used by style = \"dpd_thermostat\"");
}

TEST(ConfigDpd, ConservativeAlone) {
  const std::string text = with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                                "style = \"dpd_conservative\"\na = "
                                "18.0\ncutoff = 1.1");
  const RunConfig config = build_input(text);
  const auto& c = conservative(*config.simulation->interactions()[0]);
  EXPECT_EQ(c.params()(0, 1).a, 18.0);
  EXPECT_EQ(c.params()(0, 1).rcut, 1.1);
  EXPECT_TRUE(dpd_thermostats(config.simulation->interactions()).empty());
  EXPECT_EQ(temperature_check(*config.simulation), nullptr);
  const std::string gamma = with("a = 18.0", "a = 18.0\ngamma = 1.0", text);
  expect_error(gamma, at_line(gamma, "gamma = 1.0", "pair[0].gamma"),
               "'pair[0].gamma' is not allowed here: it is not used by style = "
               "\"dpd_conservative\"");
}

// ---------------------------------------------------------------------------------------------
// [integrator]

TEST(ConfigDpd, DpdVelocityVerletLambdaDefaultsToGrootWarrens) {
  RunConfig config = build_input(kGood);
  const auto* gw = dynamic_cast<const GrootWarrenVerlet*>(config.simulation->integrator());
  ASSERT_NE(gw, nullptr);
  EXPECT_EQ(gw->lambda(), 0.65);
  EXPECT_EQ(config.simulation->system().dt, 0.04);
  RunConfig half = build_input(with("dt = 0.04", "dt = 0.04\nlambda = 0.5"));
  EXPECT_EQ(dynamic_cast<const GrootWarrenVerlet*>(half.simulation->integrator())->lambda(), 0.5);
}

TEST(ConfigDpd, LambdaOutsideZeroOneIsOutOfRange) {
  const std::string text = with("dt = 0.04", "dt = 0.04\nlambda = 1.5");
  expect_error(text, at_line(text, "lambda", "integrator.lambda"),
               "integrator.lambda = 1.5 is out of range: must be in [0, 1]");
}

TEST(ConfigDpd, LambdaIsRefusedByOtherIntegrators) {
  const std::string text = with("style = \"dpd_vv\"\ndt = 0.04",
                                "style = \"nve\"\ndt = "
                                "0.04\nlambda = 0.6");
  expect_error(text, at_line(text, "lambda", "integrator.lambda"),
               "'integrator.lambda' is not allowed here: it is used only with style = "
               "\"dpd_vv\"");
}

TEST(ConfigDpd, ShardlowTakesTheOneThermostat) {
  RunConfig config = build_input(with("style = \"dpd_vv\"", "style = \"shardlow\""));
  EXPECT_NE(dynamic_cast<const ShardlowS1*>(config.simulation->integrator()), nullptr);
  // Shardlow integrates D and R itself: the pair loop's thermostat is off.
  EXPECT_FALSE(thermostat(*group(config).parts()[0]).enabled());
}

TEST(ConfigDpd, ShardlowWithoutADpdPairIsRefused) {
  const std::string text = with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                                "style = \"dpd_conservative\"\na = 25.0");
  const std::string shardlow = with("style = \"dpd_vv\"", "style = \"shardlow\"", text);
  const Error e = caught([&] { build_input(shardlow); });
  EXPECT_EQ(e.where(), at_line(shardlow, "\"shardlow\"", "integrator.style"));
  EXPECT_EQ(e.message(),
            "integrator.style = \"shardlow\" integrates the DPD dissipative and random forces, "
            "but no [[pair]] has them");
  EXPECT_EQ(e.hint(), "give exactly one [[pair]] with style = \"dpd\" or \"dpd_thermostat\"");
}

TEST(ConfigDpd, ShardlowWithTwoThermostatsIsRefused) {
  const std::string two =
      with("[integrator]", "[[pair]]\nstyle = \"dpd_thermostat\"\ngamma = 1.0\n\n[integrator]");
  const std::string text = with("style = \"dpd_vv\"", "style = \"shardlow\"", two);
  expect_error(text, at_line(text, "\"shardlow\"", "integrator.style"),
               "integrator.style = \"shardlow\" integrates one DPD thermostat, but 2 [[pair]] "
               "tables have one (pair[0] (style = \"dpd\"), pair[1] (style = "
               "\"dpd_thermostat\"))");
}

TEST(ConfigDpd, TwoThermostatsAtDifferentTemperaturesAreRefused) {
  const std::string text =
      with("[integrator]",
           "[[pair]]\nstyle = \"dpd_thermostat\"\ngamma = 1.0\nkT = 2.0\n\n[integrator]");
  expect_error(text, at_line(text, "kT = 2.0", "pair[1].kT"),
               "pair[1].kT = 2 differs from kT = 1 of pair[0] (style = \"dpd\"): one system has "
               "one temperature");
}

TEST(ConfigDpd, BerendsenInADpdRunIsRefused) {
  const std::string text =
      with("style = \"dpd_vv\"", "style = \"berendsen\"\ntemperature = 1.0\ntau = 0.5");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "\"berendsen\"", "integrator.style"));
  EXPECT_EQ(e.message(),
            "integrator.style = \"berendsen\" rescales velocities, but pair[0] (style = \"dpd\") "
            "is a DPD thermostat: DPD is the thermostat");
  EXPECT_NE(e.hint().find("\"dpd_vv\""), std::string::npos);
  // Without the thermostat (conservative part only) Berendsen is allowed.
  EXPECT_NO_THROW(build_input(with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                                   "style = \"dpd_conservative\"\na = 25.0", text)));
}

// ---------------------------------------------------------------------------------------------
// [barostat]

const std::string kBarostat = "\n[barostat]\npressure = 23.64\ntau = 2.0\n";

TEST(ConfigDpd, BarostatWrapsTheIntegrator) {
  RunConfig config = build_input(kGood + kBarostat);
  auto* baro = dynamic_cast<BerendsenBarostat*>(config.simulation->integrator());
  ASSERT_NE(baro, nullptr);
  EXPECT_EQ(baro->name(), "dpd_vv+barostat");
  EXPECT_NE(dynamic_cast<GrootWarrenVerlet*>(&baro->inner()), nullptr);
  EXPECT_EQ(baro->params().target_pressure, 23.64);
  EXPECT_EQ(baro->params().tau, 2.0);
  EXPECT_DOUBLE_EQ(baro->params().compressibility, 1.0 / 48.0);
  EXPECT_EQ(baro->params().coupling, BarostatParams::isotropic);
  EXPECT_EQ(baro->params().axes, (std::array<bool, 3>{true, true, true}));
  EXPECT_TRUE(baro->needs().virial);
}

TEST(ConfigDpd, AnisotropicBarostatOnChosenAxes) {
  RunConfig config = build_input(
      kGood + kBarostat +
      "compressibility = 0.05\ncoupling = \"anisotropic\"\naxes = [true, false, true]\n");
  const auto* baro = dynamic_cast<const BerendsenBarostat*>(config.simulation->integrator());
  ASSERT_NE(baro, nullptr);
  EXPECT_EQ(baro->params().compressibility, 0.05);
  EXPECT_EQ(baro->params().coupling, BarostatParams::anisotropic);
  EXPECT_EQ(baro->params().axes, (std::array<bool, 3>{true, false, true}));
}

TEST(ConfigDpd, BarostatWrapsShardlowToo) {
  RunConfig config = build_input(with("style = \"dpd_vv\"", "style = \"shardlow\"") + kBarostat);
  auto* baro = dynamic_cast<BerendsenBarostat*>(config.simulation->integrator());
  ASSERT_NE(baro, nullptr);
  EXPECT_NE(dynamic_cast<ShardlowS1*>(&baro->inner()), nullptr);
}

TEST(ConfigDpd, BarostatDefaultAxesAreThePeriodicOnes) {
  const std::string text =
      with("[particles]", "[box]\nperiodic = [true, true, false]\n\n[particles]") + kBarostat;
  // Isotropic coupling needs all three: the error says to go anisotropic.
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "[barostat]", "barostat.coupling"));
  EXPECT_EQ(e.message(),
            "barostat.coupling = \"isotropic\" scales all three axes, but axis z is not periodic");
  EXPECT_NE(e.hint().find("\"anisotropic\""), std::string::npos);
  const std::string z = text + "coupling = \"anisotropic\"\naxes = [true, true, true]\n";
  expect_error(z, at_line(z, "axes", "barostat.axes"),
               "barostat.axes scales axis z, which is not periodic");
  RunConfig config = build_input(text + "coupling = \"anisotropic\"\n");
  const auto* baro = dynamic_cast<const BerendsenBarostat*>(config.simulation->integrator());
  ASSERT_NE(baro, nullptr);
  EXPECT_EQ(baro->params().axes, (std::array<bool, 3>{true, true, false}));
}

TEST(ConfigDpd, BarostatErrors) {
  const std::string base = kGood + kBarostat;
  {
    const std::string text = with("tau = 2.0", "tau = 0.0", base);
    expect_error(text, at_line(text, "tau = 0.0", "barostat.tau"),
                 "barostat.tau = 0 is out of range: must be > 0");
  }
  {
    const std::string text = with("tau = 2.0", "tau = 0.01", base);
    expect_error(text, at_line(text, "tau = 0.01", "barostat.tau"),
                 "barostat.tau = 0.01 is out of range: must be > dt = 0.04");
  }
  {
    const std::string text = base + "compressibility = -1.0\n";
    expect_error(text, at_line(text, "compressibility", "barostat.compressibility"),
                 "barostat.compressibility = -1 is out of range: must be > 0");
  }
  {
    const std::string text = base + "coupling = \"semi\"\n";
    expect_error(text, at_line(text, "semi", "barostat.coupling"),
                 "barostat.coupling = \"semi\" is not a valid choice: must be one of "
                 "\"isotropic\", \"anisotropic\"");
  }
  {
    const std::string text = base + "axes = [true, false, true]\n";
    expect_error(text, at_line(text, "axes", "barostat.axes"),
                 "barostat.coupling = \"isotropic\" scales all three axes, but barostat.axes "
                 "leaves y out");
  }
  {
    const std::string text = base + "coupling = \"anisotropic\"\naxes = [false, false, false]\n";
    expect_error(text, at_line(text, "axes", "barostat.axes"), "barostat.axes couples no axis");
  }
  {
    const std::string text = with("pressure = 23.64\n", "", base);
    expect_error(text,
                 "in.toml:" + std::to_string(line_of(text, "[barostat]")) + ":barostat.pressure",
                 "missing required key 'barostat.pressure'");
  }
}

// ---------------------------------------------------------------------------------------------
// The end-of-run temperature check

TEST(ConfigDpd, TemperatureCheckIsAddedWithTheThermostatsKT) {
  const RunConfig config = build_input(with("kT = 1.0", "kT = 1.3"));
  const DpdTemperatureCheck* check = temperature_check(*config.simulation);
  ASSERT_NE(check, nullptr);
  EXPECT_EQ(check->target_kT(), 1.3);
  EXPECT_EQ(check->every(), 10u);
  // kT = 0 (pure dissipation) has no temperature to check.
  EXPECT_EQ(temperature_check(*build_input(with("kT = 1.0", "kT = 0.0")).simulation), nullptr);
}

namespace {

/// Samples `check` at `n` steps with the velocities drawn at kT (to round-off: the drawn set
/// is rescaled to exactly kT).
void sample_at(DpdTemperatureCheck& check, Simulation& sim, double kT, int n) {
  System& s = sim.system();
  for (int k = 0; k < n; ++k) {
    assign_maxwell_boltzmann(s.particles, kT, s.seed + static_cast<std::uint64_t>(k),
                             s.constrained_dof);
    s.step += 10;
    check.observe(sim);
  }
}

}  // namespace

TEST(ConfigDpd, TemperatureCheckWarnsAboveFivePercentWithASuggestedDt) {
  RunConfig config = build_input(kGood);
  Simulation& sim = *config.simulation;
  DpdTemperatureCheck check(1.0, 10);
  sample_at(check, sim, 2.0, 20);   // the first half is the start and is not measured
  sample_at(check, sim, 1.08, 20);  // 8% hot
  check.finish(sim);
  EXPECT_NEAR(check.mean_temperature(), 1.08, 1e-9);
  ASSERT_EQ(check.warnings().size(), 1u);
  const std::string& w = check.warnings()[0];
  EXPECT_NE(w.find("mean temperature 1.08"), std::string::npos) << w;
  EXPECT_NE(w.find("+8.0% off the DPD kT = 1"), std::string::npos) << w;
  EXPECT_NE(w.find("steps 210-400"), std::string::npos) << w;
  // dt 0.04 sqrt(0.02 / 0.08) = 0.02
  EXPECT_NE(w.find("try dt = 0.02 "), std::string::npos) << w;
}

TEST(ConfigDpd, TemperatureCheckSaysWhenTIsStillRelaxing) {
  RunConfig config = build_input(kGood);
  Simulation& sim = *config.simulation;
  DpdTemperatureCheck check(1.0, 10);
  sample_at(check, sim, 2.0, 20);
  sample_at(check, sim, 1.4, 10);  // measured half: 1.4 then 1.2, moving towards kT
  sample_at(check, sim, 1.2, 10);
  check.finish(sim);
  EXPECT_NEAR(check.mean_temperature(), 1.3, 1e-9);
  ASSERT_EQ(check.warnings().size(), 1u);
  const std::string& w = check.warnings()[0];
  EXPECT_NE(w.find("+30.0% off the DPD kT = 1"), std::string::npos) << w;
  EXPECT_NE(w.find("T is still moving towards kT (1.4 then 1.2)"), std::string::npos) << w;
  EXPECT_EQ(w.find("try dt"), std::string::npos) << w;
}

TEST(ConfigDpd, TemperatureCheckIsQuietWithinFivePercent) {
  RunConfig config = build_input(kGood);
  Simulation& sim = *config.simulation;
  DpdTemperatureCheck check(1.0, 10);
  sample_at(check, sim, 1.04, 40);
  check.finish(sim);
  EXPECT_NEAR(check.mean_temperature(), 1.04, 1e-9);
  EXPECT_TRUE(check.warnings().empty());
  // Too cold by more than 5% warns too.
  DpdTemperatureCheck cold(1.0, 10);
  sample_at(cold, sim, 0.9, 40);
  cold.finish(sim);
  ASSERT_EQ(cold.warnings().size(), 1u);
  EXPECT_NE(cold.warnings()[0].find("-10.0% off"), std::string::npos) << cold.warnings()[0];
}

TEST(ConfigDpd, TemperatureCheckSurvivesACheckpoint) {
  RunConfig config = build_input(kGood);
  Simulation& sim = *config.simulation;
  DpdTemperatureCheck check(1.0, 10);
  sample_at(check, sim, 1.2, 30);
  ByteWriter w;
  check.save_state(w);
  DpdTemperatureCheck resumed(1.0, 10);
  ByteReader r(w.bytes());
  resumed.load_state(r);
  sample_at(resumed, sim, 1.2, 10);
  resumed.finish(sim);
  EXPECT_NEAR(resumed.mean_temperature(), 1.2, 1e-9);
  EXPECT_EQ(resumed.warnings().size(), 1u);
}

TEST(ConfigDpd, RegistryListsTheDpdStyles) {
  for (const char* name : {"dpd", "dpd_thermostat", "dpd_conservative"}) {
    const PairStyle& style = pair_style(name);
    EXPECT_EQ(style.default_cutoff(PairCoefficients{}), 1.0) << name;
    EXPECT_FALSE(style.takes_epsilon_sigma) << name;
  }
  EXPECT_TRUE(pair_style("dpd").takes_repulsion && pair_style("dpd").takes_thermostat);
  EXPECT_FALSE(pair_style("dpd_thermostat").takes_repulsion);
  EXPECT_FALSE(pair_style("dpd_conservative").takes_thermostat);
}

TEST(ConfigDpd, DpdStyleGivesTheForcesOfItsTwoPartsGivenSeparately) {
  RunConfig together = build_input(kGood);
  RunConfig apart = build_input(with("style = \"dpd\"\na = 25.0\ngamma = 4.5\nkT = 1.0",
                                     "style = \"dpd_conservative\"\na = 25.0\n\n[[pair]]\nstyle = "
                                     "\"dpd_thermostat\"\ngamma = 4.5\nkT = 1.0"));
  together.simulation->setup();
  apart.simulation->setup();
  const ForceTally t1 = together.simulation->compute_forces({true, true});
  const ForceTally t2 = apart.simulation->compute_forces({true, true});
  const ParticleData& p1 = together.simulation->system().particles;
  const ParticleData& p2 = apart.simulation->system().particles;
  ASSERT_EQ(p1.n_local(), 500u);
  double largest = 0.0;
  for (std::size_t i = 0; i < p1.n_local(); ++i) {
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(p1.f[i][d], p2.f[i][d], 1e-12) << i;
    largest = std::max(largest, norm(p1.f[i]));
  }
  EXPECT_GT(largest, 1.0);  // the random and dissipative forces act from the lattice start
  EXPECT_NEAR(t1.energy, t2.energy, 1e-9 * std::abs(t2.energy));
  EXPECT_GT(t1.energy, 0.0);
  EXPECT_NEAR(t1.virial.trace(), t2.virial.trace(), 1e-9 * std::abs(t2.virial.trace()));
}

TEST(ConfigDpd, BarostatRunCompressesALowDensityStart) {
  const std::string text = with("number_density = 3.0", "number_density = 2.5") + kBarostat +
                           "\n[neighbor]\nskin = 0.5\n";
  RunConfig config = build_input(text);
  Simulation& sim = *config.simulation;
  const double v0 = sim.system().box.volume();
  sim.run(200);
  const double rho =
      static_cast<double>(sim.system().particles.n_local()) / sim.system().box.volume();
  EXPECT_LT(sim.system().box.volume(), v0);
  EXPECT_GT(rho, 2.8);  // P(2.5) is about 18 < 23.64: the box shrinks towards rho = 3
  EXPECT_LT(rho, 3.2);
}
