#include "mesopart/io/lammps_data_write.hpp"

#include <algorithm>
#include <iterator>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/tag_order.hpp"

namespace mesopart {

void write_lammps_data(std::ostream& out, const System& system, const std::string& atom_style,
                       const std::string& title) {
  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  const bool sphere = atom_style == "sphere";
  if (!sphere && atom_style != "atomic")
    throw Error(fmt::format("atom_style '{}': mesopart writes atomic or sphere", atom_style),
                "LAMMPS data output");
  const int types = system.species.size();

  // Tag order: ids 1..N in order, as write_data gives them.
  const std::vector<std::size_t> order = local_tag_order(p);

  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  std::string head = title;
  std::replace(head.begin(), head.end(), '\n', ' ');
  fmt::format_to(it, "{}\n\n{} atoms\n{} atom types\n\n", head, n, types);
  const Box& box = system.box;
  for (int d = 0; d < 3; ++d)
    fmt::format_to(it, "{} {} {}lo {}hi\n", box.lo()[d], box.hi()[d], static_cast<char>('x' + d),
                   static_cast<char>('x' + d));

  if (!sphere) {
    // atomic: one mass per type, so every particle of a species must have the same.
    std::vector<double> mass(static_cast<std::size_t>(types), -1.0);
    for (std::size_t i = 0; i < n; ++i) {
      double& m = mass[static_cast<std::size_t>(p.species[i])];
      if (m < 0) m = p.mass[i];
      if (m != p.mass[i])
        throw Error(fmt::format("species '{}' has particles of mass {} and {}: atom_style atomic "
                                "holds one mass per type",
                                system.species[p.species[i]].name, m, p.mass[i]),
                    "LAMMPS data output", "write atom_style = \"sphere\" (a mass per particle)");
    }
    fmt::format_to(it, "\nMasses\n\n");
    for (int t = 0; t < types; ++t) {
      const double m = mass[static_cast<std::size_t>(t)];
      fmt::format_to(it, "{} {} # {}\n", t + 1, m < 0 ? system.species[t].mass : m,
                     system.species[t].name);
    }
  }

  fmt::format_to(it, "\nAtoms # {}\n\n", sphere ? "sphere" : "atomic");
  for (const std::size_t i : order) {
    fmt::format_to(it, "{} {} ", p.tag[i] + 1, p.species[i] + 1);
    if (sphere) {
      const double d = 2 * p.radius[i];
      const double density = d > 0 ? p.mass[i] / (std::numbers::pi * d * d * d / 6) : p.mass[i];
      fmt::format_to(it, "{} {} ", d, density);
    }
    const Vec3& x = p.x[i];
    const Image& img = p.image[i];
    fmt::format_to(it, "{} {} {} {} {} {}\n", x.x, x.y, x.z, img[0], img[1], img[2]);
  }
  fmt::format_to(it, "\nVelocities\n\n");
  for (const std::size_t i : order) {
    const Vec3& v = p.v[i];
    fmt::format_to(it, "{} {} {} {}", p.tag[i] + 1, v.x, v.y, v.z);
    if (sphere) {
      const Vec3 w = p.omega.empty() ? Vec3{} : p.omega[i];
      fmt::format_to(it, " {} {} {}", w.x, w.y, w.z);
    }
    *it++ = '\n';
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out)
    throw Error("cannot write LAMMPS data file (stream error)", "LAMMPS data output",
                "is the disk full?");
}

}  // namespace mesopart
