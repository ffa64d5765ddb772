// The excluded volume of spherocylinders: the volume in which the centre of one fibre must lie
// for it to connect with another (gap <= delta). It sets the second-virial (mean-field) estimate
// of the percolation threshold, rho_c <V_ex> = 1, i.e. eta_c = <v> / <V_ex>, exact for slender
// isotropic rods and the reference against which the measured threshold is compared.
#pragma once
#include <cstdint>

#include "mesopart/fibres/fibre_generation.hpp"

namespace mesopart {

/// Two spherocylinders of axis segments l1, l2 (= L - D) at angle gamma, connecting within
/// delta, behave as cores of diameter d = D + delta:
///   V_ex = (4 pi / 3) d^3 + pi d^2 (l1 + l2) + 2 d l1 l2 |sin gamma|
/// (Onsager 1949; Balberg et al., Phys. Rev. B 30, 3933 (1984)).
double spherocylinder_excluded_volume(double l1, double l2, double d, double sin_gamma);

/// <V_ex> over pairs drawn from `recipe` (lengths and axes), connectivity distance delta:
/// exact for fixed lengths with isotropic (<|sin gamma|> = pi / 4) or aligned axes; otherwise the
/// mean over `pairs` pairs from CounterRng(seed, fibre_generation, ...) (deterministic).
double mean_excluded_volume(const FibreRecipe& recipe, double delta, std::uint64_t pairs = 200000,
                            std::uint64_t seed = 1);

}  // namespace mesopart
