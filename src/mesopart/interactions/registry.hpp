// The one explicit table of pair styles: the name users type ("lj", "wca", "inverse_power",
// "dpd", ...) -> what parameters the style takes, its default cut-off, and a factory that builds
// the Interaction. Adding a potential = one kernel header + one row in registry.cpp.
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

class DpdThermostat;

/// The parameters of one species pair, as a user gives them (before any kernel precomputes).
struct PairCoefficients {
  double epsilon = 1.0;  ///< energy scale
  double sigma = 1.0;    ///< length scale
  double n = 12.0;       ///< exponent (inverse_power only)
  double cutoff = 0.0;   ///< interaction range; 0 = the style's default for these sigma, n
  bool shift = true;     ///< subtract U(r_c) so the energy is continuous at the cut-off
  // DPD (Groot & Warren 1997): F^C = a (1 - r/r_c), F^D = -gamma w_R^2 (rhat.v) rhat,
  // F^R = sqrt(2 gamma kT) w_R theta / sqrt(dt) rhat with w_R = (1 - r/r_c)^weight_exponent.
  double a = 0.0;                ///< conservative repulsion a_ij (dpd, dpd_conservative)
  double gamma = 0.0;            ///< friction (dpd, dpd_thermostat)
  double kT = 1.0;               ///< thermostat temperature (dpd, dpd_thermostat)
  double weight_exponent = 1.0;  ///< exponent of w_R (dpd, dpd_thermostat)
};

/// Which parameter families a style reads (the input reader asks for exactly these).
struct PairStyle {
  std::string_view name;
  std::string_view summary;
  bool takes_exponent;       ///< uses n
  bool takes_cutoff;         ///< a user-set cut-off (wca fixes it)
  bool takes_shift;          ///< a user-set energy shift at the cut-off (lj, inverse_power)
  bool takes_epsilon_sigma;  ///< epsilon and sigma per pair, with species_params and mixing
  bool takes_repulsion;      ///< the DPD conservative amplitude a
  bool takes_thermostat;     ///< the DPD dissipative + random terms: gamma, kT, exponent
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

/// Several interactions that one input table defines and that act together (style "dpd" =
/// the Groot-Warren conservative kernel + the DPD thermostat): one name, one entry in a
/// checkpoint, the largest cut-off of its parts; forces, energies and virials add.
class InteractionGroup final : public Interaction {
 public:
  InteractionGroup(std::string name, std::vector<std::unique_ptr<Interaction>> parts);
  std::string name() const override { return name_; }
  double cutoff(int species_i, int species_j) const override;
  double radius_factor() const override;
  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override;
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;
  const std::vector<std::unique_ptr<Interaction>>& parts() const { return parts_; }

 private:
  std::string name_;
  std::vector<std::unique_ptr<Interaction>> parts_;
};

/// The DPD thermostats among `interactions` (directly or inside an InteractionGroup), in
/// order: Shardlow's integrator needs the one, the temperature check its kT.
std::vector<DpdThermostat*> dpd_thermostats(
    const std::vector<std::unique_ptr<Interaction>>& interactions);

/// Groot & Warren's mapping of the Flory-Huggins parameter to the DPD repulsion at number
/// density 3 (kT = 1): a_ij = a_ii + 3.27 chi. Approximate, and only for rho = 3.
inline constexpr double kGrootWarrenChiFactor = 3.27;
double dpd_repulsion_from_chi(double a_like, double chi);

}  // namespace mesopart
