#include "mesopart/io/dlpoly_write.hpp"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/elements.hpp"
#include "mesopart/particles/tag_order.hpp"

namespace mesopart {

namespace {

// Atoms go in tag order (local_tag_order): DL_POLY files list atoms by index, and ASE keeps the
// file's order, so a frame in storage order (which sorting changes) would permute the atoms
// between frames.

using Buffer = fmt::memory_buffer;

/// Three numbers in DL_POLY's 3 x 20 columns, each right-aligned after at least one space (a
/// record never starts with a digit: ASE's HISTORY reader skips the first character of the
/// record after the timestep line).
void vec(Buffer& buf, const Vec3& v) {
  fmt::format_to(std::back_inserter(buf), " {:>19} {:>19} {:>19}\n", v.x, v.y, v.z);
}

void cell(Buffer& buf, const Box& box) {
  const Vec3 l = box.lengths();
  vec(buf, {l.x, 0, 0});
  vec(buf, {0, l.y, 0});
  vec(buf, {0, 0, l.z});
}

void flush(std::ostream& out, const Buffer& buf, const char* what) {
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) throw Error(fmt::format("cannot write {} (stream error)", what), what, "is the disk full?");
}

/// Title records are 72 characters in DL_POLY (a72); longer ones are cut, line breaks dropped.
std::string title_record(const std::string& title) {
  std::string t = title.substr(0, 72);
  std::replace(t.begin(), t.end(), '\n', ' ');
  return t;
}

}  // namespace

int dlpoly_imcon(const Box& box) {
  const auto& p = box.periodic();
  if (p[0] && p[1] && p[2]) return 2;
  if (p[0] && p[1] && !p[2]) return 6;
  if (!p[0] && !p[1] && !p[2]) return 0;
  throw Error(fmt::format("the box is periodic on {}{}{} only: DL_POLY's cells are periodic on "
                          "every axis (imcon 1-3), on x and y (imcon 6) or on none (imcon 0)",
                          p[0] ? "x" : "", p[1] ? "y" : "", p[2] ? "z" : ""),
              "DL_POLY output", "write extxyz, a LAMMPS dump or VTK for this box instead");
}

DlpolyNames dlpoly_names(const System& system, bool species_names) {
  DlpolyNames names;
  names.per_species = species_names ? std::vector<std::string>{} : species_elements(system.species);
  if (species_names)
    for (const Species& s : system.species.all()) names.per_species.push_back(s.name);
  for (std::size_t k = 0; k < names.per_species.size(); ++k) {
    const std::string& n = names.per_species[k];
    if (n.empty() || n.size() > 8 || n.find_first_of(" \t\n") != std::string::npos)
      throw Error(fmt::format("species '{}': DL_POLY atom names are 1 to 8 characters without "
                              "spaces, '{}' is not",
                              system.species[static_cast<int>(k)].name, n),
                  "DL_POLY output",
                  species_names ? "shorten the species name, or write element symbols "
                                  "(names = \"element\")"
                                : "give the species an element of 1-2 letters");
  }
  return names;
}

void write_dlpoly_config(std::ostream& out, const System& system, const DlpolyNames& names,
                         int levcfg, const std::string& title) {
  const ParticleData& p = system.particles;
  const int imcon = dlpoly_imcon(system.box);
  const Vec3 centre = 0.5 * (system.box.lo() + system.box.hi());
  Buffer buf;
  auto it = std::back_inserter(buf);
  fmt::format_to(it, "{}\n{:>10}{:>10}{:>10}\n", title_record(title), levcfg, imcon, p.n_local());
  if (imcon > 0) cell(buf, system.box);
  for (const std::size_t i : local_tag_order(p)) {
    fmt::format_to(it, "{:<8}{:>10}\n", names.per_species[static_cast<std::size_t>(p.species[i])],
                   p.tag[i] + 1);
    vec(buf, p.x[i] - centre);
    if (levcfg >= 1) vec(buf, p.v[i]);
    if (levcfg >= 2) vec(buf, p.f[i]);
  }
  flush(out, buf, "DL_POLY CONFIG");
}

void write_dlpoly_history_header(std::ostream& out, const System& system, int keytrj,
                                 const std::string& title) {
  Buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}\n{:>10}{:>10}{:>10}\n", title_record(title), keytrj,
                 dlpoly_imcon(system.box), system.particles.n_local());
  flush(out, buf, "DL_POLY HISTORY");
}

void write_dlpoly_history_frame(std::ostream& out, const System& system, const DlpolyNames& names,
                                int keytrj) {
  const ParticleData& p = system.particles;
  const int imcon = dlpoly_imcon(system.box);
  const Vec3 centre = 0.5 * (system.box.lo() + system.box.hi());
  Buffer buf;
  auto it = std::back_inserter(buf);
  fmt::format_to(it, "timestep{:>10}{:>10}{:>10}{:>10} {} {}\n", system.step, p.n_local(), keytrj,
                 imcon, system.dt, system.time);
  if (imcon > 0) cell(buf, system.box);
  for (const std::size_t i : local_tag_order(p)) {
    fmt::format_to(it, "{:<8}{:>10} {} 0\n",
                   names.per_species[static_cast<std::size_t>(p.species[i])], p.tag[i] + 1,
                   p.mass[i]);
    vec(buf, p.x[i] - centre);
    if (keytrj >= 1) vec(buf, p.v[i]);
    if (keytrj >= 2) vec(buf, p.f[i]);
  }
  flush(out, buf, "DL_POLY HISTORY");
}

}  // namespace mesopart
