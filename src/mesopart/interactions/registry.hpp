// The one explicit table of pair styles: the name users type ("lj", "wca", "inverse_power") ->
// what parameters the style takes, its default cut-off, and a factory that builds the
// PairInteraction<Kernel>. Adding a potential = one kernel header + one row in registry.cpp.
// Plain parameters in, Interaction out: the input format (io/, simulation/) stays outside.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/interactions/interaction.hpp"
#include "mesopart/particles/species.hpp"

namespace mesopart {

/// The parameters of one species pair, as a user gives them (before any kernel precomputes).
struct PairCoefficients {
  double epsilon = 1.0;  ///< energy scale
  double sigma = 1.0;    ///< length scale
  double n = 12.0;       ///< exponent (inverse_power only)
  double cutoff = 0.0;   ///< interaction range; 0 = the style's default for these sigma, n
  bool shift = true;     ///< subtract U(r_c) so the energy is continuous at the cut-off
};

struct PairStyle {
  std::string_view name;
  std::string_view summary;
  bool takes_exponent;  ///< uses n
  bool takes_cutoff;    ///< a user-set cut-off and shift (wca fixes both)
  /// The cut-off used when none is given.
  double (*default_cutoff)(const PairCoefficients&);
  /// Builds the interaction; a cut-off of 0 (or any, when !takes_cutoff) means the default.
  std::unique_ptr<Interaction> (*make)(const PairTable<PairCoefficients>&);
};

/// Every registered style, in the order the documentation lists them.
std::span<const PairStyle> pair_styles();
std::vector<std::string> pair_style_names();
/// The style called `name`; throws Error listing the known names otherwise.
const PairStyle& pair_style(std::string_view name);
/// The cut-off `c` resolves to for `style`: c.cutoff, or the style's default when that is 0.
double resolved_cutoff(const PairStyle& style, const PairCoefficients& c);
/// Shorthand for pair_style(name).make(coefficients).
std::unique_ptr<Interaction> make_pair_interaction(std::string_view name,
                                                   const PairTable<PairCoefficients>& coefficients);

}  // namespace mesopart
