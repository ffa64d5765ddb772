// SpeciesTable: the named particle species of a run and the per-species defaults.
// Pair tables (potential parameters, cut-offs) are dense arrays indexed by (ti, tj).
#pragma once
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

struct Species {
  std::string name;
  double mass = 1.0;
  double radius = 0.5;
  /// fixed particle: not moved by forces (substrate); infinite mass in contacts
  bool frozen = false;
  Vec3 move_velocity{};     ///< a frozen particle's prescribed velocity (after move_start)
  double move_start = 0.0;  ///< time from which a frozen particle moves at move_velocity
  /// Element symbol of the species column of extxyz files (ASE reads symbols only); empty: one
  /// derived from the name or the species index (particles/elements.hpp).
  std::string element{};
  Vec3 omega{};  ///< initial angular velocity of the particles [particles] creates of it
};

class SpeciesTable {
 public:
  /// Adds a species and returns its index; names are unique.
  int add(const Species& s) {
    if (find(s.name) >= 0) throw Error("species '" + s.name + "' is defined twice", "species");
    species_.push_back(s);
    return static_cast<int>(species_.size()) - 1;
  }
  /// Index of a name, or -1.
  int find(const std::string& name) const {
    for (std::size_t k = 0; k < species_.size(); ++k)
      if (species_[k].name == name) return static_cast<int>(k);
    return -1;
  }
  int index(const std::string& name) const {
    const int k = find(name);
    if (k < 0) throw Error("unknown species '" + name + "'", "species");
    return k;
  }
  int size() const { return static_cast<int>(species_.size()); }
  const Species& operator[](int k) const { return species_[static_cast<std::size_t>(k)]; }
  Species& operator[](int k) { return species_[static_cast<std::size_t>(k)]; }
  const std::vector<Species>& all() const { return species_; }

 private:
  std::vector<Species> species_;
};

/// A dense symmetric table over species pairs.
template <class T>
class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(int n_species, const T& fill = T{})
      : n_(n_species), data_(static_cast<std::size_t>(n_species * n_species), fill) {}
  int n_species() const { return n_; }
  const T& operator()(int i, int j) const { return data_[static_cast<std::size_t>(i * n_ + j)]; }
  void set(int i, int j, const T& value) {
    data_[static_cast<std::size_t>(i * n_ + j)] = value;
    data_[static_cast<std::size_t>(j * n_ + i)] = value;
  }

 private:
  int n_ = 0;
  std::vector<T> data_;
};

}  // namespace mesopart
