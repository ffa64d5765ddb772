#include "mesopart/interactions/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "mesopart/core/error.hpp"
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

// THE table: the names users type in [[pair]] style = "...". Immutable, so no global state.
constexpr std::array kPairStyles = {
    PairStyle{"inverse_power", "U = eps (sigma/r)^n - U(r_c), soft repulsion", true, true,
              inverse_power_cutoff, make_inverse_power},
    PairStyle{"lj", "U = 4 eps [(sigma/r)^12 - (sigma/r)^6] - U(r_c), Lennard-Jones", false, true,
              lj_cutoff, make_lj},
    PairStyle{"wca", "Lennard-Jones cut at 2^(1/6) sigma and shifted up by eps (repulsive)", false,
              false, wca_cutoff, make_wca},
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

}  // namespace mesopart
