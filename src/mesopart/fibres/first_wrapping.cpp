#include "mesopart/fibres/first_wrapping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mesopart/fibres/offset_union_find.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"

namespace mesopart {

FirstWrapping first_wrapping(const FibreSet& fibres, double delta, bool stop_when_all_wrap) {
  check_fibres(fibres, delta, "first_wrapping");
  FirstWrapping result;
  const Box& box = fibres.box;
  const std::size_t n = fibres.size();
  // Cells no shorter than the largest centre-to-centre reach, (L_i + L_j)/2 + delta: every
  // image in reach is then in one of the 27 cells around (counted with their box shifts, which
  // stay distinct even with one or two cells along an axis).
  const double reach = fibres.longest() + delta;
  std::array<int, 3> cells{};
  for (int k = 0; k < 3; ++k)
    cells[k] = std::max(1, static_cast<int>(std::floor(box.length(k) / reach)));
  // On a bounded axis a centre outside [lo, hi) is counted in the end cell.
  const auto cell_of = [&](double x, int k) {
    const double f = (x - box.lo()[k]) / box.length(k);
    return std::min(cells[k] - 1, std::max(0, static_cast<int>(std::floor(f * cells[k]))));
  };
  const std::size_t n_cells = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  std::vector<std::vector<std::uint32_t>> members(n_cells);
  std::vector<Vec3> folded(n);
  OffsetUnionFind clusters;
  int periodic_axes = 0;
  for (int k = 0; k < 3; ++k) periodic_axes += box.periodic(k) ? 1 : 0;
  int wrapped_axes = 0;

  for (std::size_t a = 0; a < n; ++a) {
    Vec3 x = fibres.centre[a];
    Image ignored{0, 0, 0};
    box.wrap(x, ignored);
    folded[a] = x;
    clusters.add();
    const std::array<int, 3> c{cell_of(x.x, 0), cell_of(x.y, 1), cell_of(x.z, 2)};
    const double ha = fibres.half_segment(a);
    for (int ox = -1; ox <= 1; ++ox)
      for (int oy = -1; oy <= 1; ++oy)
        for (int oz = -1; oz <= 1; ++oz) {
          const std::array<int, 3> o{ox, oy, oz};
          std::array<int, 3> cc{};
          Image shift{0, 0, 0};
          bool inside = true;
          for (int k = 0; k < 3; ++k) {
            const int u = c[k] + o[k];
            if (!box.periodic(k)) {
              if (u < 0 || u >= cells[k]) inside = false;
              cc[k] = u;
              continue;
            }
            // Along a periodic axis with fewer than 3 cells, several offsets reach the same
            // cell through different images; each is its own candidate.
            const int wrapped = ((u % cells[k]) + cells[k]) % cells[k];
            shift[k] = (u - wrapped) / cells[k];
            cc[k] = wrapped;
          }
          if (!inside) continue;
          const std::size_t cell =
              (static_cast<std::size_t>(cc[2]) * cells[1] + cc[1]) * cells[0] + cc[0];
          for (const std::uint32_t b : members[cell]) {
            const Vec3 xb = folded[b] + Vec3{shift[0] * box.length(0), shift[1] * box.length(1),
                                             shift[2] * box.length(2)};
            const double centres = 0.5 * (fibres.length[a] + fibres.length[b]) + delta;
            if (norm2(xb - x) > centres * centres) continue;
            if (spherocylinder_gap(x, fibres.axis[a], ha, fibres.diameter[a], xb, fibres.axis[b],
                                   fibres.half_segment(b), fibres.diameter[b]) > delta)
              continue;
            ++result.contacts;
            // The bond joins a and the image `shift` of b.
            const Image winding = clusters.bond(static_cast<std::uint32_t>(a), b, shift);
            for (int k = 0; k < 3; ++k)
              if (winding[k] != 0 && result.axis[k] == FirstWrapping::never) {
                result.axis[k] = a + 1;
                ++wrapped_axes;
              }
          }
        }
    members[(static_cast<std::size_t>(c[2]) * cells[1] + c[1]) * cells[0] + c[0]].push_back(
        static_cast<std::uint32_t>(a));
    if (stop_when_all_wrap && periodic_axes > 0 && wrapped_axes == periodic_axes) break;
  }
  result.any = *std::min_element(result.axis.begin(), result.axis.end());
  return result;
}

}  // namespace mesopart
