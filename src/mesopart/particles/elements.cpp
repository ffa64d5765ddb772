#include "mesopart/particles/elements.hpp"

#include <algorithm>
#include <array>
#include <unordered_set>

namespace mesopart {

namespace {

// By atomic number, Z = index + 1.
constexpr std::array<std::string_view, 118> kSymbols{
    "H",  "He", "Li", "Be", "B",  "C",  "N",  "O",  "F",  "Ne", "Na", "Mg", "Al", "Si", "P",
    "S",  "Cl", "Ar", "K",  "Ca", "Sc", "Ti", "V",  "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn",
    "Ga", "Ge", "As", "Se", "Br", "Kr", "Rb", "Sr", "Y",  "Zr", "Nb", "Mo", "Tc", "Ru", "Rh",
    "Pd", "Ag", "Cd", "In", "Sn", "Sb", "Te", "I",  "Xe", "Cs", "Ba", "La", "Ce", "Pr", "Nd",
    "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W",  "Re",
    "Os", "Ir", "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac", "Th",
    "Pa", "U",  "Np", "Pu", "Am", "Cm", "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf", "Db",
    "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh", "Fl", "Mc", "Lv", "Ts", "Og"};

}  // namespace

bool is_element_symbol(std::string_view symbol) {
  return std::find(kSymbols.begin(), kSymbols.end(), symbol) != kSymbols.end();
}

std::vector<std::string> species_elements(const SpeciesTable& species) {
  const auto& all = species.all();
  std::vector<std::string> elements(all.size());
  std::unordered_set<std::string_view> taken;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!all[k].element.empty())
      elements[k] = all[k].element;
    else if (is_element_symbol(all[k].name))
      elements[k] = all[k].name;
    if (!elements[k].empty()) taken.insert(elements[k]);
  }
  std::size_t next = 0;  // index into kSymbols of the next candidate
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!elements[k].empty()) continue;
    // Skip symbols taken by name or explicitly; once all 118 are used, repeat from H (the
    // species_name column still tells such species apart).
    std::size_t tries = 0;
    while (tries < kSymbols.size() && taken.count(kSymbols[next % kSymbols.size()]) != 0) {
      ++next;
      ++tries;
    }
    const std::string_view symbol = kSymbols[next % kSymbols.size()];
    elements[k] = std::string(symbol);
    taken.insert(symbol);
    ++next;
  }
  return elements;
}

}  // namespace mesopart
