#include "mesopart/interactions/granular/walls.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"

namespace mesopart {

namespace {

constexpr std::uint32_t kWallsStateMagic = 0x4d57414c;  // "MWAL": Walls state layout 1
constexpr std::uint32_t kNoLocal = std::numeric_limits<std::uint32_t>::max();
/// Opposing walls: n_a . n_b below this.
constexpr double kOpposingCosine = -0.999;

std::string wall_where(const WallSpec& w) {
  return "wall." + w.name;
}

/// Elastic energy stored in one contact (the integral of the elastic part of f_n).
double elastic_energy(const ContactSettings& s, const ContactPairConstants& c, double r_star,
                      double delta) {
  if (s.normal == NormalModel::hooke) return 0.5 * s.kn * delta * delta;
  return (8.0 / 15.0) * c.e_star * std::sqrt(r_star) * delta * delta * std::sqrt(delta);
}

}  // namespace

Walls::Walls(ContactSettings settings, std::vector<GranularMaterial> species_materials,
             std::vector<bool> frozen_species, std::vector<WallSpec> walls)
    : settings_(settings),
      species_materials_(std::move(species_materials)),
      walls_(std::move(walls)) {
  if (settings_.normal == NormalModel::hooke &&
      (!(settings_.kn > 0) || !std::isfinite(settings_.kn)))
    throw Error(
        fmt::format("kn = {} must be > 0 and finite for the hooke normal law", settings_.kn),
        "walls.contact.kn", "the normal spring stiffness in force per length");
  if (!(settings_.kt_over_kn >= 0) || !std::isfinite(settings_.kt_over_kn))
    throw Error(fmt::format("kt_over_kn = {} must be >= 0 and finite", settings_.kt_over_kn),
                "walls.contact.kt_over_kn", "2/7 is the usual choice");
  if (species_materials_.empty())
    throw Error("walls need the material of every species (none given)", "walls.species",
                "give each species a granular material");
  for (std::size_t s = 0; s < species_materials_.size(); ++s)
    species_materials_[s].validate(fmt::format("walls.species[{}]", s));
  if (!frozen_species.empty() && frozen_species.size() != species_materials_.size())
    throw Error(fmt::format("{} frozen flags for {} species materials", frozen_species.size(),
                            species_materials_.size()),
                "walls.species", "give one frozen flag per species, or none");
  frozen_.assign(frozen_species.begin(), frozen_species.end());

  for (std::size_t k = 0; k < walls_.size(); ++k) {
    WallSpec& w = walls_[k];
    if (w.name.empty()) w.name = fmt::format("wall_{}", k);
    const std::string where = wall_where(w);
    for (std::size_t j = 0; j < k; ++j)
      if (walls_[j].name == w.name)
        throw Error(fmt::format("two walls are called '{}'", w.name), where,
                    "give each wall its own name");
    if (!is_finite(w.point))
      throw Error(fmt::format("point ({}, {}, {}) is not finite", w.point.x, w.point.y, w.point.z),
                  where + ".point");
    const double length = norm(w.normal);
    if (!is_finite(w.normal) || !(length > 0))
      throw Error(fmt::format("normal ({}, {}, {}) must be a nonzero finite vector", w.normal.x,
                              w.normal.y, w.normal.z),
                  where + ".normal", "the normal points from the wall into the particles' side");
    w.normal /= length;
    if (!is_finite(w.velocity))
      throw Error(fmt::format("velocity ({}, {}, {}) is not finite", w.velocity.x, w.velocity.y,
                              w.velocity.z),
                  where + ".velocity");
    if (!std::isfinite(w.start_time))
      throw Error(fmt::format("start_time = {} is not finite", w.start_time),
                  where + ".start_time");
    w.material.validate(where);
  }

  const std::size_t nw = walls_.size();
  constants_.resize(species_materials_.size() * nw);
  for (std::size_t s = 0; s < species_materials_.size(); ++s)
    for (std::size_t k = 0; k < nw; ++k)
      constants_[s * nw + k] = combine_materials(species_materials_[s], walls_[k].material);
  laws_.reserve(constants_.size());
  for (const ContactPairConstants& c : constants_) laws_.push_back(law_constants(settings_, c));
  for (std::size_t a = 0; a < nw; ++a)
    for (std::size_t b = a + 1; b < nw; ++b)
      if (dot(walls_[a].normal, walls_[b].normal) < kOpposingCosine) opposing_.emplace_back(a, b);
  wall_forces_.assign(nw, Vec3{});
  contact_counts_.assign(nw, 0);
}

int Walls::find_wall(const std::string& name) const {
  for (std::size_t k = 0; k < walls_.size(); ++k)
    if (walls_[k].name == name) return static_cast<int>(k);
  return -1;
}

Vec3 Walls::wall_point(std::size_t k, double time) const {
  const WallSpec& w = walls_[k];
  return w.point + w.velocity * std::max(0.0, time - w.start_time);
}

Vec3 Walls::wall_velocity(std::size_t k, double time) const {
  const WallSpec& w = walls_[k];
  return time >= w.start_time ? w.velocity : Vec3{};
}

double Walls::wall_area(std::size_t k, const Box& box) const {
  const WallSpec& w = walls_[k];
  for (int d = 0; d < 3; ++d) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    if (std::abs(w.normal[a]) <= 1e-9 && std::abs(w.normal[b]) <= 1e-9)
      return box.length(a) * box.length(b);
  }
  throw Error(fmt::format("the wall is not axis-aligned (normal ({:.6g}, {:.6g}, {:.6g})), so "
                          "its area is not a face of the box",
                          w.normal.x, w.normal.y, w.normal.z),
              wall_where(w), "an area (for a pressure) is defined for walls normal to x, y or z");
}

double Walls::gap(std::size_t a, std::size_t b, double time) const {
  return dot(wall_point(b, time) - wall_point(a, time), walls_[a].normal);
}

void Walls::check_species(std::int64_t tag, int species) const {
  if (species < 0 || static_cast<std::size_t>(species) >= species_materials_.size())
    throw Error(fmt::format("particle tag {} has species {}, but the walls know the materials of "
                            "{} species only",
                            tag, species, species_materials_.size()),
                "walls.species", "give every species a granular material");
}

void Walls::check(const System& system) const {
  const ParticleData& p = system.particles;
  const double t = system.time;
  double largest_diameter = 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    check_species(p.tag[i], p.species[i]);
    if (!frozen(p.species[i])) largest_diameter = std::max(largest_diameter, 2.0 * p.radius[i]);
  }
  // The walls first: with crossing walls every particle is on some wrong side.
  for (const auto& [a, b] : opposing_) {
    const double g = gap(a, b, t);
    if (!(g > 0))
      throw Error(fmt::format("walls that cross: '{}' and '{}' face each other with a gap of {} "
                              "(<= 0), leaving no room for particles",
                              walls_[a].name, walls_[b].name, g),
                  wall_where(walls_[a]), "check the points and normals of the two walls");
    if (g < largest_diameter)
      throw Error(fmt::format("walls '{}' and '{}' leave a gap of {} between them, less than the "
                              "largest particle diameter {}",
                              walls_[a].name, walls_[b].name, g, largest_diameter),
                  wall_where(walls_[a]), "move the walls apart");
  }
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (frozen(p.species[i])) continue;
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const WallSpec& w = walls_[k];
      const double h = dot(p.x[i] - wall_point(k, t), w.normal);
      if (!(h > 0))
        throw Error(fmt::format("particle tag {} at ({}, {}, {}) has its centre on the wrong side "
                                "of wall '{}' (height {} along the wall's normal)",
                                p.tag[i], p.x[i].x, p.x[i].y, p.x[i].z, w.name, h),
                    wall_where(w),
                    "the normal points into the particles' side: move the particle or the "
                    "wall, or flip the normal");
      const double overlap = p.radius[i] - h;
      if (overlap > 0.01 * p.radius[i])
        throw Error(fmt::format("particle tag {} overlaps wall '{}' by {:.6g} at the start, more "
                                "than 1% of its radius {}",
                                p.tag[i], w.name, overlap, p.radius[i]),
                    wall_where(w), "move the particle or the wall so that they do not overlap");
    }
  }
}

void Walls::align_history(const ParticleData& p) {
  const std::size_t n = p.n_local();
  const std::size_t n_blocks = (n + kSumBlock - 1) / kSumBlock;
  bool aligned = true;
  for (std::size_t b = 0; b < history_.size() && aligned; ++b)
    for (const Contact& c : history_[b])
      if (c.local >= n || c.local / kSumBlock != b || p.tag[c.local] != c.tag) {
        aligned = false;
        break;
      }
  if (aligned) {
    // Only blocks past the end can go, and they hold nothing (every contact has local < n).
    history_.resize(n_blocks);
    return;
  }
  // Particles were sorted, added or removed (or the history was loaded): find each contact's
  // particle by tag. Contacts of particles that are gone are dropped.
  std::unordered_map<std::int64_t, std::uint32_t> local_of_tag;
  local_of_tag.reserve(n);
  for (std::size_t i = 0; i < n; ++i) local_of_tag.emplace(p.tag[i], static_cast<std::uint32_t>(i));
  std::vector<Contact> all;
  for (const Block& block : history_)
    for (const Contact& c : block) {
      const auto it = local_of_tag.find(c.tag);
      if (it == local_of_tag.end()) continue;
      Contact moved = c;
      moved.local = it->second;
      all.push_back(moved);
    }
  std::sort(all.begin(), all.end(), [](const Contact& a, const Contact& b) {
    return a.local != b.local ? a.local < b.local : a.wall < b.wall;
  });
  history_.assign(n_blocks, Block{});
  for (const Contact& c : all) history_[c.local / kSumBlock].push_back(c);
}

void Walls::compute(System& system, const NeighborList&, const ForceFlags& flags,
                    ForceTally& tally) {
  const double t = system.time;
  for (const auto& [a, b] : opposing_) {
    const double g = gap(a, b, t);
    if (!(g > 0))
      throw Error(fmt::format("walls that cross: '{}' and '{}' have come to cross (gap {} at time "
                              "{})",
                              walls_[a].name, walls_[b].name, g, t),
                  fmt::format("step {}", system.step),
                  "the walls' velocities or start times bring them through each other; stop the "
                  "run earlier or change the velocities");
  }
  ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  const std::size_t nw = walls_.size();
  align_history(p);
  const std::size_t n_blocks = history_.size();
  scratch_.resize(n_blocks);

  std::vector<Vec3> point(nw), velocity(nw);
  for (std::size_t k = 0; k < nw; ++k) {
    point[k] = wall_point(k, t);
    velocity[k] = wall_velocity(k, t);
  }
  // Per block: force on each wall, contacts per wall, energy, and the first bad particle.
  std::vector<Vec3> block_force(n_blocks * nw);
  std::vector<std::size_t> block_count(n_blocks * nw, 0);
  std::vector<double> block_energy(n_blocks, 0.0);
  std::vector<std::size_t> bad_species(n_blocks, n);
  const std::size_t n_species = species_materials_.size();
  const double dt = system.dt;
  const bool energy = flags.energy;

  // One block per thread at a time: each block reads its own old contacts and writes only its
  // particles, its new contacts and its partial sums, in particle order.
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const Block& old = history_[b];
    Block& out = scratch_[b];
    out.clear();
    std::size_t cursor = 0;
    const std::size_t end = std::min(n, (b + 1) * kSumBlock);
    for (std::size_t i = b * kSumBlock; i < end; ++i) {
      const int s = p.species[i];
      if (s < 0 || static_cast<std::size_t>(s) >= n_species) {
        if (bad_species[b] == n) bad_species[b] = i;
        continue;
      }
      if (frozen(s)) continue;
      while (cursor < old.size() && old[cursor].local < i) ++cursor;
      const Vec3 xi_pos = p.x[i];
      const double r = p.radius[i];
      Vec3 fi{}, ti{};
      for (std::size_t k = 0; k < nw; ++k) {
        const Vec3& normal = walls_[k].normal;
        const double delta = r - dot(xi_pos - point[k], normal);
        Vec3 history{};
        while (cursor < old.size() && old[cursor].local == i && old[cursor].wall < k) ++cursor;
        if (cursor < old.size() && old[cursor].local == i && old[cursor].wall == k)
          history = old[cursor].xi;
        if (!(delta > 0)) continue;  // open contact: its history is dropped
        const std::size_t pair = static_cast<std::size_t>(s) * nw + k;
        const ContactPairConstants& c = constants_[pair];
        const Vec3 arm = normal * (-(r - 0.5 * delta));  // c - x_i
        const Vec3 v_rel = p.v[i] + cross(p.omega[i], arm) - velocity[k];
        ContactState state;
        state.overlap = delta;
        state.r_star = r;
        state.m_star = p.mass[i];
        state.v_n = dot(v_rel, normal);
        state.v_t = v_rel - normal * state.v_n;
        Vec3 xi_step = history;
        const ContactForce cf = contact_force(settings_, laws_[pair], state, normal, xi_step, dt);
        if (flags.advance_history) history = xi_step;
        const Vec3 force = normal * cf.f_n + cf.f_t;
        fi += force;
        ti += cross(arm, force);
        block_force[b * nw + k] -= force;
        ++block_count[b * nw + k];
        if (energy) block_energy[b] += elastic_energy(settings_, c, r, delta);
        Contact contact;
        contact.local = static_cast<std::uint32_t>(i);
        contact.wall = static_cast<std::uint32_t>(k);
        contact.tag = p.tag[i];
        contact.xi = history;
        contact.point = xi_pos + arm;
        contact.overlap = delta;
        contact.f_n = cf.f_n;
        contact.f_t = cf.f_t;
        contact.v_t = state.v_t;
        contact.sliding = cf.sliding;
        out.push_back(contact);
      }
      p.f[i] += fi;
      p.torque[i] += ti;
    }
  }
  for (std::size_t b = 0; b < n_blocks; ++b)
    if (bad_species[b] != n) check_species(p.tag[bad_species[b]], p.species[bad_species[b]]);
  history_.swap(scratch_);

  std::fill(wall_forces_.begin(), wall_forces_.end(), Vec3{});
  std::fill(contact_counts_.begin(), contact_counts_.end(), 0);
  double total_energy = 0.0;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    for (std::size_t k = 0; k < nw; ++k) {
      wall_forces_[k] += block_force[b * nw + k];
      contact_counts_[k] += block_count[b * nw + k];
    }
    total_energy += block_energy[b];
  }
  if (energy) tally.energy += total_energy;
  // No virial: the walls are external bodies (see the header).
}

std::vector<ContactRecord> Walls::contacts(const System&) const {
  std::vector<const Contact*> sorted;
  for (const Block& block : history_)
    for (const Contact& c : block) sorted.push_back(&c);
  std::sort(sorted.begin(), sorted.end(), [](const Contact* a, const Contact* b) {
    return a->tag != b->tag ? a->tag < b->tag : a->wall < b->wall;
  });
  std::vector<ContactRecord> out;
  out.reserve(sorted.size());
  for (const Contact* c : sorted) {
    ContactRecord r;
    r.tag_i = c->tag;
    r.partner = -1 - static_cast<std::int64_t>(c->wall);
    r.point = c->point;
    r.normal = walls_[c->wall].normal;
    r.overlap = c->overlap;
    r.f_n = c->f_n;
    r.f_t = c->f_t;
    r.v_t = c->v_t;
    r.sliding = c->sliding;
    out.push_back(r);
  }
  return out;
}

void Walls::save_state(ByteWriter& w) const {
  w.put(kWallsStateMagic);
  w.put<std::uint64_t>(walls_.size());
  // Sorted by (tag, wall): the bytes do not depend on the particles' array order.
  std::vector<Contact> all;
  for (const Block& block : history_) all.insert(all.end(), block.begin(), block.end());
  std::sort(all.begin(), all.end(), [](const Contact& a, const Contact& b) {
    return a.tag != b.tag ? a.tag < b.tag : a.wall < b.wall;
  });
  w.put<std::uint64_t>(all.size());
  for (const Contact& c : all) {
    w.put(c.tag);
    w.put(c.wall);
    w.put(c.xi);
    w.put(c.point);
    w.put(c.overlap);
    w.put(c.f_n);
    w.put(c.f_t);
  }
  w.put_vector(wall_forces_);
  std::vector<std::uint64_t> counts(contact_counts_.begin(), contact_counts_.end());
  w.put_vector(counts);
}

void Walls::load_state(ByteReader& r) {
  if (r.get<std::uint32_t>() != kWallsStateMagic)
    throw Error("checkpoint holds no wall state where the walls expect it", "checkpoint",
                "resume with the same input file that wrote the checkpoint");
  const auto nw = r.get<std::uint64_t>();
  if (nw != walls_.size())
    throw Error(fmt::format("checkpoint has {} walls, the input {}", nw, walls_.size()),
                "checkpoint", "resume with the same input file that wrote the checkpoint");
  const auto n_contacts = r.get<std::uint64_t>();
  Block loaded;
  for (std::uint64_t k = 0; k < n_contacts; ++k) {
    Contact c;
    c.local = kNoLocal;  // found by tag at the next compute()
    c.tag = r.get<std::int64_t>();
    c.wall = r.get<std::uint32_t>();
    c.xi = r.get<Vec3>();
    c.point = r.get<Vec3>();
    c.overlap = r.get<double>();
    c.f_n = r.get<double>();
    c.f_t = r.get<Vec3>();
    if (c.wall >= walls_.size()) throw Error("checkpoint wall state is corrupt", "checkpoint");
    loaded.push_back(c);
  }
  std::vector<Vec3> forces = r.get_vector<Vec3>();
  std::vector<std::uint64_t> counts = r.get_vector<std::uint64_t>();
  if (forces.size() != walls_.size() || counts.size() != walls_.size())
    throw Error("checkpoint wall state is corrupt", "checkpoint");
  history_.clear();
  history_.push_back(std::move(loaded));
  wall_forces_ = std::move(forces);
  contact_counts_.assign(counts.begin(), counts.end());
}

}  // namespace mesopart
