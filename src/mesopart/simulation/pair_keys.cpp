#include "mesopart/simulation/pair_keys.hpp"

#include <fmt/format.h>

#include <array>

namespace mesopart {

namespace {

std::string not_used(const PairStyle& s) {
  return fmt::format("it is not used by style = \"{}\"", s.name);
}
std::string epsilon_refusal(const PairStyle& s) {
  return s.takes_repulsion
             ? fmt::format("{}; style = \"{}\" sets its strength with a", not_used(s), s.name)
             : not_used(s);
}
std::string sigma_refusal(const PairStyle& s) {
  return fmt::format("{}; its length scale is the cut-off r_c", not_used(s));
}
std::string exponent_refusal(const PairStyle& s) {
  return s.takes_thermostat
             ? fmt::format("{}; the exponent of the DPD weight w_R is 'exponent'", not_used(s))
             : not_used(s);
}
std::string cutoff_refusal(const PairStyle& s) {
  return fmt::format("style = \"{}\" is always cut at 2^(1/6) sigma", s.name);
}
std::string shift_refusal(const PairStyle& s) {
  return s.takes_epsilon_sigma
             ? fmt::format("style = \"{}\" is always shifted", s.name)
             : fmt::format("style = \"{}\" has no energy jump to shift: U(r_c) = 0", s.name);
}
std::string thermostat_wide_refusal(const PairStyle& s) {
  return fmt::format(
      "it is used only by the DPD thermostat styles \"dpd\" and \"dpd_thermostat\", not by "
      "style = \"{}\"",
      s.name);
}

const std::array<PairKeyRow, 9>& rows() {
  static const std::array<PairKeyRow, 9> table = {
      PairKeyRow{{"epsilon", false, std::nullopt, Range::positive(), "energy scale eps"},
                 PairFamily::epsilon_sigma, &PairValues::epsilon, epsilon_refusal},
      PairKeyRow{{"sigma", false, std::nullopt, Range::positive(), "length scale sigma"},
                 PairFamily::epsilon_sigma, &PairValues::sigma, sigma_refusal},
      PairKeyRow{{"n", false, std::nullopt, Range::closed(1, 200),
                  "exponent of U = eps (sigma/r)^n"},
                 PairFamily::exponent, &PairValues::n, exponent_refusal},
      PairKeyRow{{"a", false, std::nullopt, Range::non_negative(),
                  "conservative repulsion a_ij of F^C = a (1 - r/r_c)"},
                 PairFamily::repulsion, &PairValues::a, not_used},
      PairKeyRow{{"gamma", false, std::nullopt, Range::non_negative(),
                  "DPD friction gamma of F^D = -gamma w_R^2 (rhat.v) rhat"},
                 PairFamily::thermostat, &PairValues::gamma, not_used},
      PairKeyRow{{"cutoff", false, 0.0, Range::positive(),
                  "interaction range r_c (absent: the style's default for sigma and n)"},
                 PairFamily::cutoff, &PairValues::cutoff, cutoff_refusal},
      PairKeyRow{{"shift", false, std::nullopt, Range::any(),
                  "subtract U(r_c), so the energy is continuous at the cut-off", "bool", "true"},
                 PairFamily::shift, nullptr, shift_refusal},
      PairKeyRow{{"kT", false, 1.0, Range::non_negative(), "thermostat temperature kT"},
                 PairFamily::thermostat, nullptr, thermostat_wide_refusal},
      PairKeyRow{{"exponent", false, 1.0, Range::non_negative(),
                  "exponent of the weight w_R = (1 - r/r_c)^exponent"},
                 PairFamily::thermostat, nullptr, thermostat_wide_refusal},
  };
  return table;
}

}  // namespace

std::span<const PairKeyRow> pair_keys() {
  return rows();
}

bool takes(const PairStyle& style, PairFamily family) {
  switch (family) {
    case PairFamily::epsilon_sigma: return style.takes_epsilon_sigma;
    case PairFamily::exponent: return style.takes_exponent;
    case PairFamily::repulsion: return style.takes_repulsion;
    case PairFamily::thermostat: return style.takes_thermostat;
    case PairFamily::cutoff: return style.takes_cutoff;
    case PairFamily::shift: return style.takes_shift;
  }
  return false;
}

std::vector<const PairKeyRow*> pair_keys_of(const PairStyle& style) {
  std::vector<const PairKeyRow*> out;
  for (const PairKeyRow& row : rows())
    if (takes(style, row.family)) out.push_back(&row);
  return out;
}

}  // namespace mesopart
