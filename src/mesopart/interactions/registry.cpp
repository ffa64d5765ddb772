#include "mesopart/interactions/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/kernels/lennard_jones.hpp"
#include "mesopart/interactions/pair_interaction.hpp"

namespace mesopart {

namespace {

// The default cut-offs. inverse_power: where the unshifted energy has fallen to 1e-6 eps,
// r_c = sigma 10^(6/n) (1.32 sigma for n = 50, 1.78 sigma for n = 24), but at most 3 sigma so
// soft exponents (n < 12) do not reach across the box. lj: the customary 2.5 sigma.
double inverse_power_cutoff(const PairCoefficients& c) {
  return c.sigma * std::min(3.0, std::pow(10.0, 6.0 / c.n));
}
double lj_cutoff(const PairCoefficients& c) {
  return 2.5 * c.sigma;
}
double wca_cutoff(const PairCoefficients& c) {
  return std::pow(2.0, 1.0 / 6.0) * c.sigma;
}
// DPD: r_c is the unit of length (Groot & Warren), so 1 whatever the other parameters.
double dpd_cutoff(const PairCoefficients&) {
  return 1.0;
}

/// The Kernel's parameter table, pair by pair, from make_params(coefficients, cut-off).
template <class Kernel, class MakeParams>
std::unique_ptr<Interaction> build(const PairTable<PairCoefficients>& c, bool takes_cutoff,
                                   double (*default_cutoff)(const PairCoefficients&),
                                   MakeParams make_params) {
  const int n = c.n_species();
  PairTable<typename Kernel::Params> table(n);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      const PairCoefficients& p = c(a, b);
      const double rc = takes_cutoff && p.cutoff > 0.0 ? p.cutoff : default_cutoff(p);
      table.set(a, b, make_params(p, rc));
    }
  return std::make_unique<PairInteraction<Kernel>>(std::move(table));
}

std::unique_ptr<Interaction> make_inverse_power(const PairTable<PairCoefficients>& c) {
  return build<InversePower>(c, true, inverse_power_cutoff,
                             [](const PairCoefficients& p, double rc) {
                               return InversePower::make(p.epsilon, p.sigma, p.n, rc, p.shift);
                             });
}
std::unique_ptr<Interaction> make_lj(const PairTable<PairCoefficients>& c) {
  return build<LennardJones>(c, true, lj_cutoff, [](const PairCoefficients& p, double rc) {
    return LennardJones::make(p.epsilon, p.sigma, rc, p.shift);
  });
}
std::unique_ptr<Interaction> make_wca(const PairTable<PairCoefficients>& c) {
  return build<WeeksChandlerAndersen>(c, false, wca_cutoff, [](const PairCoefficients& p, double) {
    return WeeksChandlerAndersen::make_wca(p.epsilon, p.sigma);
  });
}

std::unique_ptr<Interaction> make_dpd_conservative(const PairTable<PairCoefficients>& c) {
  return build<DpdConservative>(c, true, dpd_cutoff, [](const PairCoefficients& p, double rc) {
    return DpdConservative::make(p.a, rc);
  });
}
std::unique_ptr<DpdThermostat> make_thermostat(const PairTable<PairCoefficients>& c,
                                               bool with_repulsion) {
  const int n = c.n_species();
  PairTable<DpdThermostatParams> table(n);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      const PairCoefficients& p = c(a, b);
      DpdThermostatParams t;
      t.gamma = p.gamma;
      t.kT = p.kT;
      t.rcut = p.cutoff > 0.0 ? p.cutoff : dpd_cutoff(p);
      t.exponent = p.weight_exponent;
      if (with_repulsion) t.a = p.a;
      table.set(a, b, t);
    }
  return std::make_unique<DpdThermostat>(std::move(table));
}
std::unique_ptr<Interaction> make_dpd_thermostat(const PairTable<PairCoefficients>& c) {
  return make_thermostat(c, false);
}
std::unique_ptr<Interaction> make_dpd(const PairTable<PairCoefficients>& c) {
  // All three Groot-Warren terms in one pass over the list (F^C fused into the thermostat's
  // loop: 39% less time than two passes, bench_dpd), in a group named "dpd" so that inputs
  // and checkpoints say what the user wrote. Shardlow switches off only D and R.
  std::vector<std::unique_ptr<Interaction>> parts;
  parts.push_back(make_thermostat(c, true));
  return std::make_unique<InteractionGroup>("dpd", std::move(parts));
}

// THE table: the names users type in [[pair]] style = "...". Immutable, so no global state.
constexpr std::array kPairStyles = {
    // name, summary, n, cutoff, shift, epsilon+sigma, a, gamma+kT+exponent, cut-off, make
    PairStyle{"inverse_power", "U = eps (sigma/r)^n - U(r_c), soft repulsion", true, true, true,
              true, false, false, inverse_power_cutoff, make_inverse_power},
    PairStyle{"lj", "U = 4 eps [(sigma/r)^12 - (sigma/r)^6] - U(r_c), Lennard-Jones", false, true,
              true, true, false, false, lj_cutoff, make_lj},
    PairStyle{"wca", "Lennard-Jones cut at 2^(1/6) sigma and shifted up by eps (repulsive)", false,
              false, false, true, false, false, wca_cutoff, make_wca},
    PairStyle{"dpd", "Groot-Warren DPD: F^C = a (1 - r/r_c) plus the dissipative and random forces",
              false, true, false, false, true, true, dpd_cutoff, make_dpd},
    PairStyle{"dpd_thermostat",
              "the DPD dissipative and random forces alone, on top of another pair style", false,
              true, false, false, false, true, dpd_cutoff, make_dpd_thermostat},
    PairStyle{"dpd_conservative", "the Groot-Warren soft repulsion F = a (1 - r/r_c) alone", false,
              true, false, false, true, false, dpd_cutoff, make_dpd_conservative},
};

}  // namespace

std::span<const PairStyle> pair_styles() {
  return kPairStyles;
}

std::vector<std::string> pair_style_names() {
  std::vector<std::string> names;
  for (const auto& s : kPairStyles) names.emplace_back(s.name);
  return names;
}

const PairStyle& pair_style(std::string_view name) {
  for (const auto& s : kPairStyles)
    if (s.name == name) return s;
  std::string list;
  for (const auto& s : kPairStyles)
    list += (list.empty() ? "" : ", ") + fmt::format("\"{}\"", s.name);
  throw Error(fmt::format("unknown pair style \"{}\": must be one of {}", name, list), "pair");
}

double resolved_cutoff(const PairStyle& style, const PairCoefficients& c) {
  return style.takes_cutoff && c.cutoff > 0.0 ? c.cutoff : style.default_cutoff(c);
}

std::unique_ptr<Interaction> make_pair_interaction(
    std::string_view name, const PairTable<PairCoefficients>& coefficients) {
  return pair_style(name).make(coefficients);
}

InteractionGroup::InteractionGroup(std::string name,
                                   std::vector<std::unique_ptr<Interaction>> parts)
    : name_(std::move(name)), parts_(std::move(parts)) {}

double InteractionGroup::cutoff(int species_i, int species_j) const {
  double rc = 0.0;
  for (const auto& part : parts_) rc = std::max(rc, part->cutoff(species_i, species_j));
  return rc;
}

double InteractionGroup::radius_factor() const {
  double factor = 0.0;
  for (const auto& part : parts_) factor = std::max(factor, part->radius_factor());
  return factor;
}

void InteractionGroup::compute(System& system, const NeighborList& list, const ForceFlags& flags,
                               ForceTally& tally) {
  for (const auto& part : parts_) part->compute(system, list, flags, tally);
}

void InteractionGroup::save_state(ByteWriter& w) const {
  for (const auto& part : parts_) part->save_state(w);
}

void InteractionGroup::load_state(ByteReader& r) {
  for (const auto& part : parts_) part->load_state(r);
}

std::vector<DpdThermostat*> dpd_thermostats(
    const std::vector<std::unique_ptr<Interaction>>& interactions) {
  std::vector<DpdThermostat*> found;
  for (const auto& inter : interactions) {
    if (auto* t = dynamic_cast<DpdThermostat*>(inter.get())) found.push_back(t);
    if (const auto* group = dynamic_cast<const InteractionGroup*>(inter.get())) {
      const std::vector<DpdThermostat*> inner = dpd_thermostats(group->parts());
      found.insert(found.end(), inner.begin(), inner.end());
    }
  }
  return found;
}

double dpd_repulsion_from_chi(double a_like, double chi) {
  return a_like + kGrootWarrenChiFactor * chi;
}

}  // namespace mesopart
