// ForceEvaluator: the one seam through which forces are evaluated. It owns the Comm (a
// SerialComm unless given another), the neighbour list and the interactions, and runs the
// sequence every caller needs: ghosts and list rebuilt when the list asks (spatial sort on its
// schedule first), else ghosts moved with their sources; forces zeroed; each interaction in the
// order added; ghost forces folded back for a half list. Simulation, FIRE (through
// Simulation::compute_forces), the tests and the benchmarks go through it, so a parallel Comm
// changes one place. The pieces (rebuild, update_ghosts, compute, fold_forces) are public for
// the set-up, the resume and the kernels a benchmark times alone; evaluate() is their sum.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mesopart/comm/comm.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/interactions/interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

class ForceEvaluator {
 public:
  /// A default list (configure() or the caller sets its cut-offs) and a SerialComm.
  ForceEvaluator();
  /// A list the caller has set up (skin, storage, cut-offs), and a SerialComm.
  explicit ForceEvaluator(NeighborList list);
  ForceEvaluator(NeighborList list, std::unique_ptr<Comm> comm);

  void add_interaction(std::unique_ptr<Interaction> interaction);
  const std::vector<std::unique_ptr<Interaction>>& interactions() const { return interactions_; }
  NeighborList& list() { return list_; }
  const NeighborList& list() const { return list_; }
  const Comm& comm() const { return *comm_; }
  /// Reorder the locals spatially every this many list builds, counting the first (0 = never,
  /// the default: the index of a particle stays as it was added; Simulation sets 20).
  void set_sort_every(std::uint64_t builds) { sort_every_ = builds; }
  std::uint64_t sort_every() const { return sort_every_; }

  /// Gives the list the cut-off per species pair that the interactions ask (the largest any
  /// of them asks, one list serving all) and their largest radius factor, and refuses a
  /// periodic box shorter than twice the cut-off.
  void configure(const System& system);
  /// Ghosts and list for the current positions: first a spatial sort when the schedule says
  /// so (member indices of rigid bodies follow), then Comm::build and NeighborList::build.
  void rebuild(System& system);
  /// The resume case: ghosts and list as they were at the last build before the checkpoint,
  /// from the list's saved reference positions and box, then the ghosts moved to the current
  /// positions, so the continuation lists exactly the pairs, in the order, the uninterrupted
  /// run had. Only valid when has_reference_for(system).
  void rebuild_at_reference(System& system);
  /// The list holds reference positions (it was built, or loaded) for these locals.
  bool has_reference_for(const System& system) const;
  /// Moves the ghosts with their sources (no rebuild).
  void update_ghosts(System& system) const;
  /// Ghosts and list fit for the current positions: rebuilt (after check_displacements) when
  /// the list needs it, else the ghosts moved. Returns whether it rebuilt.
  bool refresh(System& system);
  /// refresh(), then compute() with the owned interactions.
  ForceTally evaluate(System& system, const ForceFlags& flags);
  /// The forces of the owned interactions on the ghosts and list as they are: forces zeroed,
  /// each interaction in order, ghost forces folded back for a half list.
  ForceTally compute(System& system, const ForceFlags& flags);
  /// The same with interactions the caller holds (a test or a benchmark of one kernel).
  ForceTally compute(System& system, const ForceFlags& flags,
                     std::span<Interaction* const> interactions);
  ForceTally compute(System& system, const ForceFlags& flags, Interaction& interaction);
  /// Adds ghost forces and torques to their owners when the list is half (a full list
  /// computes every local's force in its own row: nothing to fold).
  void fold_forces(ParticleData& p) const;
  /// Throws Error (naming the step) when a local is non-finite, left a bounded axis, or moved
  /// farther since the last build than the list can have covered. Called before a rebuild.
  void check_displacements(const System& system) const;

  /// The list's state (reference positions, build count) for a checkpoint; the interactions'
  /// states are saved by their owner in its own order.
  void save_state(ByteWriter& w) const { list_.save_state(w); }
  void load_state(ByteReader& r) { list_.load_state(r); }

 private:
  std::unique_ptr<Comm> comm_;
  NeighborList list_;
  std::vector<std::unique_ptr<Interaction>> interactions_;
  std::uint64_t sort_every_ = 0;
};

}  // namespace mesopart
