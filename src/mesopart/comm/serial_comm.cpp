#include "mesopart/core/parallel.hpp"
#include "mesopart/comm/serial_comm.hpp"

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

void SerialComm::build(ParticleData& p, const Box& box, double ghost_width) const {
  p.clear_ghosts();
  for (std::size_t i = 0; i < p.n_local(); ++i) box.wrap(p.x[i], p.image[i]);
  // The exact ghost count first: a ghost made along axis d is shifted along d only, so along
  // every later axis it lies where its source does, and a particle near k faces in all has
  // prod(1 + faces near along each axis) - 1 ghosts.
  std::size_t ghosts = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    std::size_t images = 1;
    for (int d = 0; d < 3; ++d)
      if (box.periodic(d))
        images *= 1 + static_cast<std::size_t>(p.x[i][d] < box.lo()[d] + ghost_width) +
                  static_cast<std::size_t>(p.x[i][d] >= box.hi()[d] - ghost_width);
    ghosts += images - 1;
  }
  p.reserve_ghosts(ghosts);
  for (int d = 0; d < 3; ++d) {
    if (!box.periodic(d)) continue;
    const double l = box.length(d);
    if (l < ghost_width)
      throw Error(fmt::format("periodic box length {} along {} is shorter than the interaction "
                              "range plus skin ({})",
                              l, "xyz"[d], ghost_width),
                  "box", "make the box larger, or reduce the cut-off or the neighbour skin");
    // Scan locals and the ghosts made along earlier axes; ghosts made along this axis are
    // not scanned again (they would only duplicate).
    const std::size_t n_scan = p.n_total();
    for (std::size_t k = 0; k < n_scan; ++k) {
      const double xd = p.x[k][d];
      const std::uint32_t src =
          k < p.n_local() ? static_cast<std::uint32_t>(k) : p.ghost_source[k - p.n_local()];
      GhostShift base = k < p.n_local() ? GhostShift{0, 0, 0} : p.ghost_shift[k - p.n_local()];
      if (xd < box.lo()[d] + ghost_width) {
        GhostShift s = base;
        s[d] = static_cast<std::int8_t>(s[d] + 1);
        p.add_ghost(src, s, box);
      }
      if (xd >= box.hi()[d] - ghost_width) {
        GhostShift s = base;
        s[d] = static_cast<std::int8_t>(s[d] - 1);
        p.add_ghost(src, s, box);
      }
    }
  }
}

void SerialComm::update_ghosts(ParticleData& p, const Box& box) const {
  const Vec3 l = box.lengths();
  const std::size_t nl = p.n_local();
  const std::size_t ng = p.n_ghost();
#pragma omp parallel for schedule(static) if (ng >= kParallelMinimum)
  for (std::size_t g = 0; g < ng; ++g) {
    const std::uint32_t s = p.ghost_source[g];
    const GhostShift& sh = p.ghost_shift[g];
    p.x[nl + g] = p.x[s] + Vec3{sh[0] * l.x, sh[1] * l.y, sh[2] * l.z};
    p.v[nl + g] = p.v[s];
    p.omega[nl + g] = p.omega[s];
  }
}

void SerialComm::fold_forces(ParticleData& p) const {
  // Serial on purpose: several ghosts may share a source, and a fixed order keeps the sums
  // identical for any thread count.
  const std::size_t nl = p.n_local();
  for (std::size_t g = 0; g < p.n_ghost(); ++g) {
    const std::uint32_t s = p.ghost_source[g];
    p.f[s] += p.f[nl + g];
    p.torque[s] += p.torque[nl + g];
    p.f[nl + g] = {};
    p.torque[nl + g] = {};
  }
}

}  // namespace mesopart
