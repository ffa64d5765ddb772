#include "mesopart/simulation/force_evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/comm/serial_comm.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/particles/spatial_sort.hpp"

namespace mesopart {

ForceEvaluator::ForceEvaluator() : ForceEvaluator(NeighborList{}) {}

ForceEvaluator::ForceEvaluator(NeighborList list)
    : ForceEvaluator(std::move(list), std::make_unique<SerialComm>()) {}

ForceEvaluator::ForceEvaluator(NeighborList list, std::unique_ptr<Comm> comm)
    : comm_(std::move(comm)), list_(std::move(list)) {
  if (!comm_) throw Error("a force evaluator needs a Comm", "simulation");
}

void ForceEvaluator::add_interaction(std::unique_ptr<Interaction> interaction) {
  interactions_.push_back(std::move(interaction));
}

void ForceEvaluator::configure(const System& system) {
  // One list serves all interactions: the cut-off per species pair is the largest any
  // interaction asks for.
  const int ns = std::max(1, system.species.size());
  PairTable<double> cut(ns, 0.0);
  double radius_factor = 0.0;
  for (const auto& inter : interactions_) {
    for (int a = 0; a < ns; ++a)
      for (int b = a; b < ns; ++b) cut.set(a, b, std::max(cut(a, b), inter->cutoff(a, b)));
    radius_factor = std::max(radius_factor, inter->radius_factor());
  }
  list_.set_species_cutoffs(cut);
  list_.set_radius_factor(radius_factor);
  const double rc = list_.max_cutoff(system.particles);
  for (int d = 0; d < 3; ++d)
    if (system.box.periodic(d) && system.box.length(d) < 2.0 * rc)
      throw Error(fmt::format("periodic box length {} along {} is less than twice the cut-off "
                              "{} (a particle would see two images of one neighbour)",
                              system.box.length(d), "xyz"[d], rc),
                  "box", "enlarge the box or shorten the cut-off");
}

void ForceEvaluator::rebuild(System& system) {
  ParticleData& p = system.particles;
  if (sort_every_ > 0 && list_.builds() % sort_every_ == 0) {
    p.clear_ghosts();
    p.permute_local(spatial_sort_order(p, system.box, list_.ghost_width(p)));
    if (!system.bodies.empty()) refresh_member_indices(system);
  }
  comm_->build(p, system.box, list_.ghost_width(p));
  list_.build(p, system.box);
}

bool ForceEvaluator::has_reference_for(const System& system) const {
  return list_.reference_positions().size() == system.particles.n_local();
}

void ForceEvaluator::rebuild_at_reference(System& system) {
  // Rebuild ghosts and list from the positions of the last build, exactly as the
  // uninterrupted run had them, then put the current positions back.
  ParticleData& p = system.particles;
  const std::uint64_t builds = list_.builds();
  p.clear_ghosts();
  std::vector<Vec3> current(p.x.begin(), p.x.end());
  std::copy(list_.reference_positions().begin(), list_.reference_positions().end(), p.x.begin());
  // The box as it was at that build (a barostat rescales it about its centre since).
  Box build_box = system.box;
  build_box.set_lengths(list_.reference_box_lengths());
  comm_->build(p, build_box, list_.ghost_width(p));
  list_.build(p, build_box);
  list_.set_builds(builds);
  std::copy(current.begin(), current.end(), p.x.begin());
  comm_->update_ghosts(p, system.box);
}

void ForceEvaluator::update_ghosts(System& system) const {
  comm_->update_ghosts(system.particles, system.box);
}

bool ForceEvaluator::refresh(System& system) {
  if (!list_.needs_rebuild(system.particles, system.box)) {
    update_ghosts(system);
    return false;
  }
  if (list_.builds() > 0) check_displacements(system);
  rebuild(system);
  return true;
}

ForceTally ForceEvaluator::evaluate(System& system, const ForceFlags& flags) {
  refresh(system);
  return compute(system, flags);
}

ForceTally ForceEvaluator::compute(System& system, const ForceFlags& flags) {
  system.particles.zero_forces();
  ForceTally tally;
  for (const auto& inter : interactions_) inter->compute(system, list_, flags, tally);
  fold_forces(system.particles);
  return tally;
}

ForceTally ForceEvaluator::compute(System& system, const ForceFlags& flags,
                                   std::span<Interaction* const> interactions) {
  system.particles.zero_forces();
  ForceTally tally;
  for (Interaction* inter : interactions) inter->compute(system, list_, flags, tally);
  fold_forces(system.particles);
  return tally;
}

ForceTally ForceEvaluator::compute(System& system, const ForceFlags& flags,
                                   Interaction& interaction) {
  Interaction* const one[] = {&interaction};
  return compute(system, flags, one);
}

void ForceEvaluator::fold_forces(ParticleData& p) const {
  if (list_.storage() == NeighborStorage::half) comm_->fold_forces(p);
}

void ForceEvaluator::check_displacements(const System& system) const {
  const ParticleData& p = system.particles;
  const auto& ref = list_.reference_positions();
  const double rc = list_.max_cutoff(p);
  const double max_jump = 0.5 * list_.skin() + 0.5 * rc;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const double d2 = norm2(p.x[i] - ref[i]);
    if (!std::isfinite(d2) || !std::isfinite(norm2(p.v[i])))
      throw Error(fmt::format("particle tag {} has a non-finite position or velocity (NaN or "
                              "inf) at step {}",
                              p.tag[i], system.step),
                  fmt::format("step {}", system.step),
                  "the time step is too large or particles overlapped; reduce dt or minimise "
                  "the starting configuration");
    // The list is checked every step, so at the previous step every particle was within
    // skin/2 of its reference and no pair was missed; the list is rebuilt now. A particle
    // that nevertheless got farther than skin/2 + r_c/2 jumped more than half an interaction
    // range in ONE step: the time step is far too large and the dynamics is meaningless.
    if (rc > 0.0 && d2 > max_jump * max_jump)
      throw Error(fmt::format("particle tag {} moved {:.4g} since the last neighbour-list build, "
                              "more than half the interaction range ({:.4g}) in one step",
                              p.tag[i], std::sqrt(d2), 0.5 * rc),
                  fmt::format("step {}", system.step),
                  "the time step is far too large for these forces: reduce dt");
    for (int d = 0; d < 3; ++d)
      if (!system.box.periodic(d) &&
          (p.x[i][d] < system.box.lo()[d] || p.x[i][d] >= system.box.hi()[d]))
        throw Error(fmt::format("particle tag {} left the bounded box along {} ({} = {})", p.tag[i],
                                "xyz"[d], "xyz"[d], p.x[i][d]),
                    fmt::format("step {}", system.step),
                    "add walls on that axis, make it periodic, or reduce dt");
  }
}

}  // namespace mesopart
