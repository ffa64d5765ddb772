// The keys of a [[pair]] table as rows: for each key its family (which PairStyle flag makes a
// style read it), where it may appear ([[pair]] only, or also per species pair in
// [[pair.coeff]]), its range, default and meaning, and why a style that does not read it
// refuses it. The TOML reader (config_pair.cpp) reads exactly these rows, the Python API lists
// them per style (mesopart.styles()), and a docs test checks the input reference names each.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mesopart/interactions/registry.hpp"
#include "mesopart/simulation/style_key.hpp"

namespace mesopart {

/// Values a user may give for one species pair; absent ones are nullopt.
struct PairValues {
  std::optional<double> epsilon, sigma, n, cutoff;
  std::optional<double> a, gamma;  ///< DPD
};

/// The parameter families of PairStyle (one flag each).
enum class PairFamily { epsilon_sigma, exponent, repulsion, thermostat, cutoff, shift };

struct PairKeyRow {
  /// name, default (none: every species pair needs a value), range, meaning; shift is a
  /// bool (type "bool", default_text "true")
  StyleKey key;
  PairFamily family;
  /// Where a per-pair value goes; nullptr for a key of the whole table (shift, kT, exponent),
  /// which [[pair.coeff]] does not take.
  std::optional<double> PairValues::*field = nullptr;
  /// Why a style without this family refuses the key.
  std::string (*refusal)(const PairStyle& style) = nullptr;
};

/// Every [[pair]] key of every style, in the order the input reference lists them.
std::span<const PairKeyRow> pair_keys();
/// Whether `style` reads the keys of `family`.
bool takes(const PairStyle& style, PairFamily family);
/// The rows `style` reads.
std::vector<const PairKeyRow*> pair_keys_of(const PairStyle& style);

}  // namespace mesopart
