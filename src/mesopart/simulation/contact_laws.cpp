#include "mesopart/simulation/contact_laws.hpp"

namespace mesopart {

const std::vector<NormalLawRow>& normal_laws() {
  static const std::vector<NormalLawRow> rows = {
      {"hooke", "linear spring-dashpot, F = kn overlap (Cundall & Strack)", NormalModel::hooke,
       {{"kn", false, std::nullopt, Range::positive(), "Normal spring stiffness (force/length)."}},
       "linear"},
      {"hertz", "Hertz, F ~ E* sqrt(R*) overlap^3/2, damping calibrated to the restitution",
       NormalModel::hertz, {}, "mindlin"},
      {"hkk", "Hertz-Kuwabara-Kono: Hertz with viscoelastic damping from each material's hkk_a",
       NormalModel::hkk, {}, "mindlin"},
  };
  return rows;
}

const std::vector<TangentialLawRow>& tangential_laws() {
  static const std::vector<TangentialLawRow> rows = {
      {"none", "no tangential force", TangentialModel::none, {}},
      {"linear", "a linear tangential spring kt = kt_over_kn kn with Coulomb friction",
       TangentialModel::linear,
       {{"kt_over_kn", false, 2.0 / 7.0, Range::positive(),
         "Tangential over normal stiffness."}}},
      {"mindlin", "Mindlin's tangential stiffness 8 G* sqrt(R* overlap) with Coulomb friction",
       TangentialModel::mindlin, {}},
  };
  return rows;
}

}  // namespace mesopart
