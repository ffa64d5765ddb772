#include "mesopart/particles/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

// Basis sites in units of the lattice constant.
constexpr std::array<Vec3, 1> kScBasis{{{0.0, 0.0, 0.0}}};
constexpr std::array<Vec3, 2> kBccBasis{{{0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}}};
constexpr std::array<Vec3, 4> kFccBasis{
    {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}}};

std::span<const Vec3> basis(LatticeType type) {
  switch (type) {
    case LatticeType::sc:
      return kScBasis;
    case LatticeType::bcc:
      return kBccBasis;
    case LatticeType::fcc:
      return kFccBasis;
  }
  throw Error("unknown lattice type", "lattice");
}

// Sites in unit-cell coordinates (a = 1, origin 0), in the documented order.
std::vector<Vec3> unit_sites(LatticeType type, const std::array<int, 3>& cells) {
  for (int d = 0; d < 3; ++d)
    if (cells[d] < 1)
      throw Error(fmt::format("lattice cell count along {} is {}; it must be at least 1", "xyz"[d],
                              cells[d]),
                  "lattice");
  const auto b = basis(type);
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) *
              static_cast<std::size_t>(cells[2]) * b.size());
  for (int cz = 0; cz < cells[2]; ++cz)
    for (int cy = 0; cy < cells[1]; ++cy)
      for (int cx = 0; cx < cells[0]; ++cx)
        for (const Vec3& s : b) out.push_back(Vec3{double(cx), double(cy), double(cz)} + s);
  return out;
}

}  // namespace

int sites_per_cell(LatticeType type) {
  return static_cast<int>(basis(type).size());
}

double nearest_neighbor_distance_factor(LatticeType type) {
  switch (type) {
    case LatticeType::sc:
      return 1.0;
    case LatticeType::bcc:
      return std::sqrt(3.0) / 2.0;
    case LatticeType::fcc:
      return 1.0 / std::sqrt(2.0);
  }
  throw Error("unknown lattice type", "lattice");
}

std::string lattice_name(LatticeType type) {
  switch (type) {
    case LatticeType::sc:
      return "sc";
    case LatticeType::bcc:
      return "bcc";
    case LatticeType::fcc:
      return "fcc";
  }
  throw Error("unknown lattice type", "lattice");
}

LatticeType lattice_type_from_name(const std::string& name) {
  if (name == "sc") return LatticeType::sc;
  if (name == "bcc") return LatticeType::bcc;
  if (name == "fcc") return LatticeType::fcc;
  throw Error(fmt::format("unknown lattice '{}'", name), "lattice", "choose sc, bcc or fcc");
}

double lattice_constant_for_density(LatticeType type, double number_density) {
  if (!(number_density > 0.0) || !std::isfinite(number_density))
    throw Error(fmt::format("number density {} must be positive", number_density), "lattice");
  return std::cbrt(sites_per_cell(type) / number_density);
}

std::vector<Vec3> lattice_positions(LatticeType type, std::array<int, 3> cells,
                                    double lattice_constant, Vec3 origin) {
  if (!(lattice_constant > 0.0) || !std::isfinite(lattice_constant))
    throw Error(fmt::format("lattice constant {} must be positive", lattice_constant), "lattice");
  std::vector<Vec3> sites = unit_sites(type, cells);
  for (Vec3& s : sites) s = origin + lattice_constant * s;
  return sites;
}

std::array<int, 3> lattice_cells_for_count(LatticeType type, std::size_t n, const Box& box) {
  const double k = sites_per_cell(type);
  const Vec3 l = box.lengths();
  // Cells per unit length for exactly n sites, floored, then grown one axis at a time (the
  // axis with the widest spacing) until n sites fit: the smallest near-isotropic lattice.
  const double per_length = std::cbrt(static_cast<double>(n) / (k * box.volume()));
  std::array<int, 3> cells{};
  for (int d = 0; d < 3; ++d)
    cells[d] = std::max(1, static_cast<int>(std::floor(l[d] * per_length)));
  auto sites = [&] { return static_cast<double>(cells[0]) * cells[1] * cells[2] * k; };
  while (sites() < static_cast<double>(n)) {
    int widest = 0;
    for (int d = 1; d < 3; ++d)
      if (l[d] / cells[d] > l[widest] / cells[widest]) widest = d;
    ++cells[widest];
  }
  return cells;
}

std::vector<Vec3> lattice_for_count(LatticeType type, std::size_t n, const Box& box) {
  if (n == 0) return {};
  const std::array<int, 3> cells = lattice_cells_for_count(type, n, box);
  // sc has its site at the cell corner: shift by half a spacing; bcc and fcc have sites at
  // 0 and 1/2: shift by a quarter. Either way the sites sit symmetrically in the box.
  const double shift = type == LatticeType::sc ? 0.5 : 0.25;
  Vec3 spacing;
  for (int d = 0; d < 3; ++d) spacing[d] = box.length(d) / cells[d];
  std::vector<Vec3> sites = unit_sites(type, cells);
  sites.resize(n);
  for (Vec3& s : sites) s = box.lo() + hadamard(s + Vec3{shift, shift, shift}, spacing);
  return sites;
}

}  // namespace mesopart
