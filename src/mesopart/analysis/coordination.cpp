#include "mesopart/analysis/coordination.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"
#include "mesopart/neighbor/cell_grid.hpp"

namespace mesopart {

namespace {

bool species_flag(const std::vector<bool>& flags, int s) {
  return flags[static_cast<std::size_t>(s)];
}

void check_species_table(const std::vector<bool>& flags, const char* name, int s,
                         std::int64_t tag) {
  if (!flags.empty() && (s < 0 || static_cast<std::size_t>(s) >= flags.size()))
    throw Error(fmt::format("particle tag {} has species {}, but {} has {} entries", tag, s, name,
                            flags.size()),
                "coordination",
                fmt::format("give {} one entry per species (or leave it empty)", name));
}

}  // namespace

CoordinationResult coordination(const ParticleData& p, const Box& box,
                                const CoordinationOptions& opt) {
  const std::size_t n = p.n_local();
  if (!opt.extra_contacts.empty() && opt.extra_contacts.size() != n)
    throw Error(fmt::format("extra_contacts has {} entries for {} local particles",
                            opt.extra_contacts.size(), n),
                "coordination");
  if (!std::isfinite(opt.contact_tolerance))
    throw Error("contact_tolerance is not finite", "coordination");
  if (opt.region)
    for (int d = 0; d < 3; ++d)
      if (!(opt.region->second[d] > opt.region->first[d]))
        throw Error(fmt::format("the coordination region is empty along axis {}", d),
                    "coordination", "give region lo < hi on every axis");
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(fmt::format("{} particles: too many for the contact search", n), "coordination");

  // The contact network: every local of a species that is not excluded, in compact indices.
  std::vector<std::uint32_t> member;  // compact index -> local index
  std::vector<Vec3> folded;
  double max_radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const int s = p.species[i];
    check_species_table(opt.count_species, "count_species", s, p.tag[i]);
    check_species_table(opt.exclude_partner_species, "exclude_partner_species", s, p.tag[i]);
    if (!opt.extra_contacts.empty() && opt.extra_contacts[i] < 0)
      throw Error(fmt::format("extra_contacts for particle tag {} is negative", p.tag[i]),
                  "coordination");
    const double r = p.radius[i];
    Vec3 x = p.x[i];
    if (!(r >= 0.0) || !std::isfinite(r) || !is_finite(x))
      throw Error(fmt::format("particle tag {} has a radius or position that is not finite or "
                              "negative",
                              p.tag[i]),
                  "coordination");
    if (!opt.exclude_partner_species.empty() && species_flag(opt.exclude_partner_species, s))
      continue;
    Image ignored{0, 0, 0};
    box.wrap(x, ignored);
    member.push_back(static_cast<std::uint32_t>(i));
    folded.push_back(x);
    max_radius = std::max(max_radius, r);
  }
  const std::size_t m = member.size();
  const double range = 2.0 * max_radius + opt.contact_tolerance;
  for (int d = 0; d < 3; ++d)
    if (box.periodic(d) && range > 0.5 * box.length(d))
      throw Error(fmt::format("the largest contact distance {} exceeds half the periodic box "
                              "length {} along axis {}",
                              range, box.length(d), d),
                  "coordination",
                  "a pair could touch through two images; use a larger (replicated) box");

  // Contacts, as a CSR list per network particle (partners in compact indices, cell order).
  std::vector<std::uint32_t> offsets(m + 1, 0);
  std::vector<std::uint32_t> partners;
  if (range > 0.0 && m > 1) {
    CellGrid grid;
    grid.build(folded, m, box, range, 0.0);
    const auto& start = grid.start();
    const auto& order = grid.order();
    const auto& cell_of = grid.particle_cell();
    const int dims[3] = {grid.cells(0), grid.cells(1), grid.cells(2)};
    Vec3 length, half_length;
    for (int d = 0; d < 3; ++d) {
      length[d] = box.length(d);
      half_length[d] =
          box.periodic(d) ? 0.5 * box.length(d) : std::numeric_limits<double>::infinity();
    }
    // Calls touch(b) for every partner b of a, in a fixed order (cell stencil, then cell order).
    auto for_each_contact = [&](std::uint32_t a, auto&& touch) {
      const int c = cell_of[a];
      const int cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
      std::array<int, 3> nx{}, ny{}, nz{};
      const int kx = axis_neighbours(cx, dims[0], box.periodic(0), nx);
      const int ky = axis_neighbours(cy, dims[1], box.periodic(1), ny);
      const int kz = axis_neighbours(cz, dims[2], box.periodic(2), nz);
      const double ra = p.radius[member[a]];
      for (int iz = 0; iz < kz; ++iz)
        for (int iy = 0; iy < ky; ++iy)
          for (int ix = 0; ix < kx; ++ix) {
            const int other = grid.cell_index(nx[ix], ny[iy], nz[iz]);
            for (std::uint32_t k = start[other]; k < start[other + 1]; ++k) {
              const std::uint32_t b = order[k];
              if (b == a) continue;
              const double reach = ra + p.radius[member[b]] + opt.contact_tolerance;
              if (!(reach > 0.0)) continue;
              Vec3 d = folded[b] - folded[a];
              // Folded positions differ by less than L, so the minimum image is one shift.
              for (int q = 0; q < 3; ++q) {
                if (d[q] > half_length[q]) {
                  d[q] -= length[q];
                } else if (d[q] < -half_length[q]) {
                  d[q] += length[q];
                }
              }
              if (norm2(d) < reach * reach) touch(b);
            }
          }
    };
    [[maybe_unused]] const bool parallel = m >= kParallelMinimum;
#ifdef MESOPART_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (parallel)
#endif
    for (std::size_t a = 0; a < m; ++a) {
      std::uint32_t count = 0;
      for_each_contact(static_cast<std::uint32_t>(a), [&](std::uint32_t) { ++count; });
      offsets[a + 1] = count;
    }
    for (std::size_t a = 0; a < m; ++a) offsets[a + 1] += offsets[a];
    partners.resize(offsets[m]);
#ifdef MESOPART_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (parallel)
#endif
    for (std::size_t a = 0; a < m; ++a) {
      std::uint32_t slot = offsets[a];
      for_each_contact(static_cast<std::uint32_t>(a),
                       [&](std::uint32_t b) { partners[slot++] = b; });
    }
  }

  // z per network particle: its contacts plus the ones the caller saw (walls).
  std::vector<int> z(m);
  for (std::size_t a = 0; a < m; ++a)
    z[a] = static_cast<int>(offsets[a + 1] - offsets[a]) +
           (opt.extra_contacts.empty() ? 0 : opt.extra_contacts[member[a]]);
  std::vector<char> alive(m, 1);
  if (opt.remove_rattlers) {
    // Peel: a removed particle lowers its live partners' counts, which may make them rattlers
    // too. Each particle is pushed once, when its count first drops below the threshold; the
    // surviving set (the k-core) does not depend on the order.
    std::vector<std::uint32_t> pending;
    // Members of a never_rattler species are never pushed (a substrate holds grains up).
    std::vector<char> fixed(m, 0);
    if (!opt.never_rattler_species.empty())
      for (std::size_t a = 0; a < m; ++a)
        fixed[a] = species_flag(opt.never_rattler_species, p.species[member[a]]) ? 1 : 0;
    for (std::size_t a = 0; a < m; ++a)
      if (!fixed[a] && z[a] < opt.rattler_threshold)
        pending.push_back(static_cast<std::uint32_t>(a));
    while (!pending.empty()) {
      const std::uint32_t a = pending.back();
      pending.pop_back();
      alive[a] = 0;
      for (std::uint32_t k = offsets[a]; k < offsets[a + 1]; ++k) {
        const std::uint32_t b = partners[k];
        if (!alive[b]) continue;
        if (z[b]-- == opt.rattler_threshold && !fixed[b]) pending.push_back(b);
      }
    }
  }

  CoordinationResult result;
  result.z.assign(n, -1);
  for (std::size_t a = 0; a < m; ++a) {
    const std::size_t i = member[a];
    if (!opt.count_species.empty() && !species_flag(opt.count_species, p.species[i])) continue;
    if (opt.region) {
      bool inside = true;
      for (int d = 0; d < 3; ++d)
        inside =
            inside && folded[a][d] >= opt.region->first[d] && folded[a][d] < opt.region->second[d];
      if (!inside) continue;
    }
    if (!alive[a]) {
      ++result.rattlers;
      continue;
    }
    const int za = z[a];
    result.z[i] = za;
    if (result.histogram.size() <= static_cast<std::size_t>(za))
      result.histogram.resize(static_cast<std::size_t>(za) + 1, 0);
    ++result.histogram[static_cast<std::size_t>(za)];
    ++result.counted;
    result.contacts += static_cast<std::size_t>(za);
  }
  result.mean = result.counted > 0
                    ? static_cast<double>(result.contacts) / static_cast<double>(result.counted)
                    : 0.0;
  return result;
}

}  // namespace mesopart
