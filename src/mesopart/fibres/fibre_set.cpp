#include "mesopart/fibres/fibre_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesopart/core/error.hpp"

namespace mesopart {

void FibreSet::add(const Vec3& c, const Vec3& u, double l, double d) {
  const double n = norm(u);
  centre.push_back(c);
  axis.push_back(n > 0 ? u / n : u);
  length.push_back(l);
  diameter.push_back(d);
}

double FibreSet::volume(std::size_t i) const {
  const double d = diameter[i];
  return std::numbers::pi * d * d * (length[i] - d) / 4.0 + std::numbers::pi * d * d * d / 6.0;
}

double FibreSet::total_volume() const {
  double v = 0.0;
  for (std::size_t i = 0; i < size(); ++i) v += volume(i);
  return v;
}

double FibreSet::longest() const {
  return length.empty() ? 0.0 : *std::max_element(length.begin(), length.end());
}

void check_fibres(const FibreSet& f, double delta, const std::string& where) {
  if (f.axis.size() != f.size() || f.length.size() != f.size() || f.diameter.size() != f.size())
    throw Error("fibre arrays of different lengths", where);
  if (!(delta >= 0.0) || !std::isfinite(delta))
    throw Error(fmt::format("connectivity distance delta = {} is negative", delta), where,
                "delta is the surface-to-surface distance below which two fibres connect: "
                "0 (touching) or more (tunnelling)");
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double d = f.diameter[i], l = f.length[i];
    if (!(d > 0.0) || !std::isfinite(d))
      throw Error(fmt::format("fibre {} has diameter {}", i, d), where, "D must be > 0");
    if (!(l >= d) || !std::isfinite(l))
      throw Error(fmt::format("fibre {} has L = {} < D = {} (L/D = {:.4g} < 1)", i, l, d, l / d),
                  where, "L is measured tip to tip, so L/D >= 1 (L = D is a sphere)");
    if (!(norm2(f.axis[i]) > 0.0))
      throw Error(fmt::format("fibre {} has a zero axis", i), where);
  }
  const double reach = f.longest() + delta;
  for (int k = 0; k < 3; ++k)
    if (f.box.periodic(k) && !(f.box.length(k) > reach))
      throw Error(fmt::format("the box is {:.6g} long along {} but a fibre reaches {:.6g} "
                              "(L_max + delta): it would meet its own periodic image",
                              f.box.length(k), "xyz"[k], reach),
                  where, "make the box longer than the longest fibre plus delta");
}

}  // namespace mesopart
