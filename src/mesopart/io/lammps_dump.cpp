#include "mesopart/io/lammps_dump.hpp"

#include <iterator>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

void write_lammps_dump_frame(std::ostream& out, const System& system) {
  write_lammps_dump_frame(out, system, !system.bodies.empty());
}

void write_lammps_dump_frame(std::ostream& out, const System& system, bool omega) {
  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  const Box& box = system.box;
  const auto boundary = [&](int d) { return box.periodic(d) ? "pp" : "ff"; };

  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  fmt::format_to(it, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", system.step, n);
  fmt::format_to(it, "ITEM: BOX BOUNDS {} {} {}\n", boundary(0), boundary(1), boundary(2));
  for (int d = 0; d < 3; ++d) fmt::format_to(it, "{} {}\n", box.lo()[d], box.hi()[d]);
  const bool bodies = !system.bodies.empty();
  fmt::format_to(it, "ITEM: ATOMS id type x y z vx vy vz ix iy iz radius mass{}{}\n",
                 omega ? " omegax omegay omegaz" : "", bodies ? " quatw quati quatj quatk" : "");
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.x[i];
    const Vec3& v = p.v[i];
    const Image& img = p.image[i];
    fmt::format_to(it, "{} {} {} {} {} {} {} {} {} {} {} {} {}", p.tag[i] + 1, p.species[i] + 1,
                   x.x, x.y, x.z, v.x, v.y, v.z, img[0], img[1], img[2], p.radius[i], p.mass[i]);
    if (omega) fmt::format_to(it, " {} {} {}", p.omega[i].x, p.omega[i].y, p.omega[i].z);
    if (bodies) {
      const Quat q = p.body[i] >= 0
                         ? system.bodies.orientation[static_cast<std::size_t>(p.body[i])]
                         : Quat::identity();
      fmt::format_to(it, " {} {} {} {}", q.w, q.x, q.y, q.z);
    }
    *it++ = '\n';
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out)
    throw Error("cannot write LAMMPS dump frame (stream error)", "lammps dump",
                "is the disk full?");
}

}  // namespace mesopart
