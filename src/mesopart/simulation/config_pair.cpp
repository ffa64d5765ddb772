#include "mesopart/simulation/config_pair.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config_particles.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/pair_keys.hpp"

namespace mesopart {

using config_detail::located;
using config_detail::species_index;

namespace {

/// The per-pair keys of `style` (the rows with a field: they may appear both in [[pair]] and in
/// [[pair.coeff]]), each with its row's range; the per-pair keys of other families are refused
/// with the row's reason.
PairValues read_pair_values(const TomlTable& t, const PairStyle& style) {
  PairValues v;
  for (const PairKeyRow& row : pair_keys()) {
    if (!row.field) continue;
    if (takes(style, row.family))
      v.*row.field = t.find<double>(row.key.name, row.key.range);
    else
      t.forbid(row.key.name, row.refusal(style));
  }
  return v;
}

/// Per-species epsilon and sigma ([[pair.species_params]]) combined by `mixing`, for every
/// species pair; for styles without epsilon and sigma, `global` for every pair.
std::map<std::pair<int, int>, PairValues> mixed_pair_values(const TomlTable& t,
                                                            const PairStyle& style,
                                                            const PairValues& global,
                                                            const SpeciesTable& species) {
  const int ns = species.size();
  std::map<std::pair<int, int>, PairValues> pairs;
  if (!style.takes_epsilon_sigma) {
    const std::string reason = fmt::format(
        "style = \"{}\" has no per-species epsilon or sigma; give a per species "
        "pair in [[pair.coeff]]",
        style.name);
    t.forbid("species_params", reason);
    t.forbid("mixing", reason);
    for (int a = 0; a < ns; ++a)
      for (int b = a; b < ns; ++b) pairs[{a, b}] = global;
    return pairs;
  }
  const std::string mixing = t.optional_choice("mixing", "geometric", {"geometric", "arithmetic"});
  std::vector<PairValues> per_species(static_cast<std::size_t>(ns), global);
  std::vector<bool> seen(static_cast<std::size_t>(ns), false);
  for (const TomlTable& sp : t.tables("species_params")) {
    const int k = species_index(sp, "species", sp.required<std::string>("species"), species);
    if (seen[static_cast<std::size_t>(k)])
      sp.fail("species", fmt::format("species '{}' has two [[pair.species_params]] tables in {}",
                                     species[k].name, t.path()));
    seen[static_cast<std::size_t>(k)] = true;
    const auto eps = sp.find<double>("epsilon", Range::positive());
    const auto sigma = sp.find<double>("sigma", Range::positive());
    if (!eps && !sigma)
      sp.fail("species", fmt::format("{} for '{}' gives neither epsilon nor sigma", sp.path(),
                                     species[k].name));
    if (eps) per_species[static_cast<std::size_t>(k)].epsilon = eps;
    if (sigma) per_species[static_cast<std::size_t>(k)].sigma = sigma;
    sp.finish();
  }

  // Mixed values for every pair; the explicit [[pair.coeff]] go on top.
  auto mix = [&](const std::optional<double>& a, const std::optional<double>& b,
                 bool arithmetic) -> std::optional<double> {
    if (!a || !b) return std::nullopt;
    return arithmetic ? 0.5 * (*a + *b) : std::sqrt(*a * *b);
  };
  for (int a = 0; a < ns; ++a)
    for (int b = a; b < ns; ++b) {
      const PairValues& va = per_species[static_cast<std::size_t>(a)];
      const PairValues& vb = per_species[static_cast<std::size_t>(b)];
      PairValues v = global;
      v.epsilon = mix(va.epsilon, vb.epsilon, false);
      v.sigma = mix(va.sigma, vb.sigma, mixing == "arithmetic");
      pairs[{a, b}] = v;
    }
  return pairs;
}

}  // namespace

std::unique_ptr<Interaction> read_pair(const TomlTable& t, const SpeciesTable& species) {
  const std::string name = t.required_choice("style", pair_style_names());
  const PairStyle& style = pair_style(name);
  const PairValues global = read_pair_values(t, style);
  // The keys of the whole table (rows without a field): the energy shift, and the
  // thermostat-wide values (one temperature per thermostat, one weight shape).
  std::map<std::string, double, std::less<>> whole;
  for (const PairKeyRow& row : pair_keys()) {
    if (row.field) continue;
    const bool read = takes(style, row.family);
    if (!read) t.forbid(row.key.name, row.refusal(style));
    if (row.key.type == "bool") {
      const bool fallback = row.key.default_text == "true";
      whole[row.key.name] = (read ? t.optional<bool>(row.key.name, fallback) : fallback) ? 1 : 0;
    } else {
      whole[row.key.name] =
          read ? t.optional<double>(row.key.name, *row.key.fallback, row.key.range)
               : *row.key.fallback;
    }
  }
  const bool shift = whole.at("shift") != 0.0;
  const double kT = whole.at("kT");
  const double weight_exponent = whole.at("exponent");

  const int ns = species.size();
  std::map<std::pair<int, int>, PairValues> pairs = mixed_pair_values(t, style, global, species);
  std::map<std::pair<int, int>, std::string> coeff_where;
  std::map<std::pair<int, int>, std::optional<double>> chi;  ///< DPD: given for unlike pairs
  for (const TomlTable& c : t.tables("coeff")) {
    const auto names = c.required<std::vector<std::string>>("species");
    if (names.size() != 2)
      c.fail("species", fmt::format("{} must name two species, e.g. [\"A\", \"B\"]; it has {}",
                                    c.key_path("species"), names.size()));
    int a = species_index(c, "species", names[0], species);
    int b = species_index(c, "species", names[1], species);
    if (a > b) std::swap(a, b);
    if (coeff_where.count({a, b}))
      c.fail("species", fmt::format("species pair ({}, {}) has two [[pair.coeff]] tables in {} "
                                    "(the other at {})",
                                    names[0], names[1], t.path(), coeff_where[{a, b}]));
    coeff_where[{a, b}] = c.where("species");
    const PairValues given = read_pair_values(c, style);
    for (const PairKeyRow& row : pair_keys())
      if (!row.field && row.family == PairFamily::thermostat && style.takes_thermostat)
        c.forbid(row.key.name, fmt::format("one thermostat has one {}: give it in [[pair]] ({})",
                                           row.key.name, t.path()));
    if (style.takes_repulsion) {
      const auto x = c.find<double>("chi", Range::any());
      if (x && given.a)
        c.fail("chi", fmt::format("{} gives both a and chi: give one (a_ij = a_ii + {} chi)",
                                  c.path(), kGrootWarrenChiFactor));
      if (x && a == b)
        c.fail("chi",
               fmt::format("{} is for unlike species pairs; ({}, {}) is a like pair",
                           c.key_path("chi"), names[0], names[1]),
               "give a for a like pair");
      if (x) chi[{a, b}] = x;
    } else {
      c.forbid("chi", fmt::format("it is used only by styles \"dpd\" and \"dpd_conservative\", "
                                  "not by style = \"{}\"",
                                  style.name));
    }
    PairValues& v = pairs[{a, b}];
    for (const PairKeyRow& row : pair_keys())
      if (row.field && given.*row.field) v.*row.field = given.*row.field;
    c.finish();
  }

  auto lacking = [&](int a, int b, const char* what) {
    t.fail("style",
           fmt::format("{} (style = \"{}\") has no {} for species pair ({}, {})", t.path(),
                       style.name, what, species[a].name, species[b].name),
           style.takes_epsilon_sigma
               ? fmt::format("give {} in this [[pair]] table, in [[pair.species_params]] for both "
                             "species, or in a [[pair.coeff]] with species = [\"{}\", \"{}\"]",
                             what, species[a].name, species[b].name)
               : fmt::format("give {} in this [[pair]] table or in a [[pair.coeff]] with "
                             "species = [\"{}\", \"{}\"]",
                             what, species[a].name, species[b].name));
  };
  // Flory-Huggins chi -> a_ij from the like pairs' a (their mean when they differ).
  for (const auto& [ab, x] : chi) {
    const auto [a, b] = ab;
    if (!pairs[{a, a}].a) lacking(a, a, "a (a_ij)");
    if (!pairs[{b, b}].a) lacking(b, b, "a (a_ij)");
    const double a_like = 0.5 * (*pairs[{a, a}].a + *pairs[{b, b}].a);
    const double a_ij = dpd_repulsion_from_chi(a_like, *x);
    if (a_ij < 0.0)
      t.fail("coeff",
             fmt::format("chi = {} for species pair ({}, {}) gives a_ij = {} + {} chi = {:.6g} < 0",
                         *x, species[a].name, species[b].name, a_like, kGrootWarrenChiFactor, a_ij),
             "a negative a attracts without bound; use chi >= -a_ii / 3.27");
    pairs[{a, b}].a = a_ij;
  }

  PairTable<PairCoefficients> table(ns);
  for (const auto& [ab, v] : pairs) {
    const auto [a, b] = ab;
    if (style.takes_epsilon_sigma && !v.epsilon) lacking(a, b, "epsilon");
    if (style.takes_epsilon_sigma && !v.sigma) lacking(a, b, "sigma");
    if (style.takes_exponent && !v.n) lacking(a, b, "n");
    if (style.takes_repulsion && !v.a) lacking(a, b, "a (a_ij)");
    if (style.takes_thermostat && !v.gamma) lacking(a, b, "gamma");
    PairCoefficients c;
    if (v.epsilon) c.epsilon = *v.epsilon;
    if (v.sigma) c.sigma = *v.sigma;
    if (v.n) c.n = *v.n;
    c.cutoff = v.cutoff.value_or(0.0);
    c.shift = shift;
    c.a = v.a.value_or(0.0);
    c.gamma = v.gamma.value_or(0.0);
    c.kT = kT;
    c.weight_exponent = weight_exponent;
    table.set(a, b, c);
  }
  t.finish();
  return located(t.where("style"), [&] { return style.make(table); });
}

}  // namespace mesopart
