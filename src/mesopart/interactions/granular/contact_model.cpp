#include "mesopart/interactions/granular/contact_model.hpp"

#include <fmt/format.h>

namespace mesopart {

void GranularMaterial::validate(const std::string& where) const {
  auto fail = [&](const std::string& key, const std::string& what, const std::string& hint) {
    throw Error(fmt::format("{} = {}", key, what), where + "." + key, hint);
  };
  if (!(young > 0) || !std::isfinite(young))
    fail("young", fmt::format("{} must be > 0 and finite", young),
         "Young's modulus in force per area of your units (e.g. 3e9 for 3 GPa in SI)");
  if (!(poisson > -1.0 && poisson < 0.5))
    fail("poisson", fmt::format("{} is outside (-1, 0.5)", poisson),
         "the Poisson ratio of a stable isotropic solid lies in (-1, 0.5); 0.3 is typical");
  if (!(restitution > 0.0 && restitution <= 1.0))
    fail("restitution", fmt::format("{} is outside (0, 1]", restitution),
         "1 is elastic; e -> 0 would need infinite damping");
  if (!(mu_s >= 0) || !std::isfinite(mu_s))
    fail("mu_s", fmt::format("{} must be >= 0", mu_s), "static friction coefficient");
  if (!(mu_k >= 0) || !std::isfinite(mu_k))
    fail("mu_k", fmt::format("{} must be >= 0", mu_k), "kinetic friction coefficient");
  if (mu_k > mu_s)
    fail("mu_k", fmt::format("{} is larger than mu_s = {}", mu_k, mu_s),
         "kinetic friction cannot exceed static friction: set mu_k <= mu_s");
  if (!(hkk_a >= 0) || !std::isfinite(hkk_a))
    fail("hkk_a", fmt::format("{} must be >= 0", hkk_a),
         "the Kuwabara-Kono dissipative time A (0: elastic)");
}

}  // namespace mesopart
