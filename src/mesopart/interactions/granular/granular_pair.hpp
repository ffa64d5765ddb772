// GranularPair: sphere-sphere contacts of frictional elastic grains (DEM), pair style
// "granular". Every listed pair with overlap delta = r_i + r_j - |x_i - x_j| > 0 gets the
// force of contact_model.hpp (hooke / hertz / hkk normal law, linear / mindlin tangential
// spring with Coulomb friction); F = f_n n + f_t on i, -F on j, torque (c - x) x F about each
// centre (c: the contact point midway through the overlap). The tangential history lives in
// a ContactHistory keyed by tag pairs.
#pragma once
#include <string>
#include <vector>

#include "mesopart/interactions/granular/contact_batch.hpp"
#include "mesopart/interactions/granular/contact_history.hpp"
#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/interaction.hpp"

namespace mesopart {

/// The shortest contact time of a system: what limits its time step.
struct ContactTimeEstimate {
  double time = 0.0;        ///< +infinity when no contact can happen (no movable particles)
  std::string description;  ///< which species (pair), which formula, the numbers
};

class GranularPair final : public Interaction {
 public:
  /// One material and one frozen flag per species (a frozen species, e.g. a substrate, has
  /// infinite mass in contacts; two frozen spheres do not interact at all). Throws Error for
  /// an invalid material (where = "pair.granular.species <k>"), a hooke law without kn > 0,
  /// or tables of different sizes.
  GranularPair(ContactSettings settings, std::vector<GranularMaterial> materials,
               std::vector<bool> frozen);

  std::string name() const override { return "granular"; }
  /// Contacts need no species cut-off: the list takes pairs within r_i + r_j + skin.
  double cutoff(int, int) const override { return 0.0; }
  double radius_factor() const override { return 1.0; }

  /// Adds contact forces and torques. Half list (Newton III, phased rows: locals and ghosts
  /// get their share; fold the ghosts back afterwards) or full list (each row sums its own
  /// force and torque). Bit-identical for any thread count. flags.energy adds the elastic
  /// energy of every contact: the normal spring (hooke (1/2) k_n delta^2, hertz and hkk
  /// (8/15) E* sqrt(R*) delta^(5/2)) plus the tangential spring (1/2) k_t |xi|^2 with this
  /// step's k_t and xi. flags.virial adds (x_i - x_j) (x) F_i per contact. Needs dt > 0 when
  /// a tangential law is on.
  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override;

  /// The contacts of the last compute() (positions must not have moved since), one record
  /// per touching pair oriented so that tag_i < partner, sorted by (tag_i, partner). Throws
  /// Error when `list` is not the list of the last compute().
  std::vector<ContactRecord> contacts(const System& system, const NeighborList& list) const;

  /// The shortest contact time over the species present: hooke: hooke_contact_time(k_n, m*,
  /// zeta) with m* of the lightest particle of each species, over the species pairs;
  /// hertz/hkk: the smallest Rayleigh time of a (movable) particle.
  ContactTimeEstimate shortest_contact_time(const System& system) const;
  /// The largest dt allowed, as a fraction of shortest_contact_time(): 0.2 of the Rayleigh
  /// time (hertz, hkk: the usual DEM rule, ~20 steps per Hertz impact at the speeds of a
  /// pour), 0.1 of the hooke contact time (10 steps per contact).
  double max_dt_fraction() const { return settings_.normal == NormalModel::hooke ? 0.1 : 0.2; }
  /// Simulation::setup's hook: stops a run whose dt exceeds max_dt_fraction() of the shortest
  /// contact time (naming the species, the time and a dt to use: half the limit) and notes the
  /// contact time and the dt's share of it.
  void check_setup(const System& system, std::vector<std::string>& notes) const override;

  /// The contact history (saved and restored with the checkpoint).
  void save_state(ByteWriter& w) const override { history().save_state(w); }
  void load_state(ByteReader& r) override { history().load_state(r); }

  /// The variant of the batch contact kernel that compute() uses: best_batch_isa() by default.
  /// portable, avx2 and reference (contact_force() per contact, the slow twin) give the same
  /// bits (test_granular_batch.cpp). Throws Error when this CPU cannot run `isa`.
  void set_batch_isa(BatchIsa isa);
  BatchIsa batch_isa() const { return batch_isa_; }

  /// Whether the contact loop prefetches its neighbours' data: `automatic` (the default) does
  /// when the particle arrays and the list exceed kPrefetchWorkingSet. Prefetching changes no
  /// result, only the time a step takes; always/never let a test or a benchmark choose.
  enum class Prefetch { automatic, always, never };
  void set_prefetch(Prefetch mode) { prefetch_ = mode; }
  Prefetch prefetch() const { return prefetch_; }

  const ContactSettings& settings() const { return settings_; }
  const std::vector<GranularMaterial>& materials() const { return materials_; }
  const PairTable<ContactPairConstants>& pair_constants() const { return constants_; }
  /// The contact histories, one per list entry (the loop works on a copy in its own order:
  /// these bring the entry-ordered values up to date first).
  const ContactHistory& history() const {
    store_work_history();
    return history_;
  }
  ContactHistory& history() {
    store_work_history();
    work_valid_ = false;  // the caller may change the values: reload them at the next compute()
    return history_;
  }
  /// Last f_n and f_t per list entry, kept only by a compute() with ForceFlags::contact_forces
  /// (entries of pairs that did not touch are stale).
  const std::vector<double>& last_normal_forces() const { return last_fn_; }
  const std::vector<Vec3>& last_tangential_forces() const { return last_ft_; }

 private:
  // The contact loop prefetches its neighbours' data when the particle arrays and the list
  // exceed this estimate of the cache one core can count on (the memory a step streams through:
  // x, v, omega, f, torque, radius, mass per particle; neighbour index and history per entry).
  static constexpr std::size_t kPrefetchWorkingSet = std::size_t{8} << 20;
  static constexpr std::size_t kBytesPerParticle = 5 * sizeof(Vec3) + 2 * sizeof(double);
  static constexpr std::size_t kBytesPerEntry = sizeof(std::uint32_t) + sizeof(Vec3);
  static constexpr std::uint32_t kPrefetchAhead = 32;  // list entries: ~5 rows of a bed

  void compute_impl(System& system, const NeighborList& list, const ForceFlags& flags,
                    ForceTally& tally);
  /// Builds the loop's working copy (work_*) for a half list from history_.
  void load_work_history(const NeighborList& list);
  /// Writes the working copy back into history_ (entry order), if there is one.
  void store_work_history() const;

  ContactSettings settings_;
  std::vector<GranularMaterial> materials_;
  std::vector<bool> frozen_;
  std::vector<unsigned char> frozen_flag_;  ///< frozen_ as bytes, for the loop
  PairTable<ContactPairConstants> constants_;
  std::vector<LawConstants> batch_laws_;  ///< law_constants() per (si, sj), row-major
  BatchIsa batch_isa_ = BatchIsa::portable;
  Prefetch prefetch_ = Prefetch::automatic;
  mutable ContactHistory history_;
  // A half list's loop reads the list and the histories in its own order: z layer by layer,
  // rows in layer_rows() order (the order the loop visits them). This working copy holds the
  // neighbour index, the list entry and the history of every entry in that order, so that the
  // loop streams through them instead of jumping between the rows of the other layers (in
  // list order a layer's rows are scattered across the whole list). Built at the first
  // compute() after a list build; written back to history_ when the list changes and before
  // anyone reads history_.
  std::vector<std::uint32_t> work_start_;  ///< per slot of layer_rows(): first work entry
  std::vector<std::uint32_t> work_nbr_;    ///< neighbour index per work entry
  std::vector<std::uint32_t> work_entry_;  ///< list entry (index into history_) per work entry
  mutable std::vector<Vec3> work_xi_;      ///< the histories, in work order
  mutable bool work_valid_ = false;        ///< work_* hold the current histories (history_ may lag)
  std::uint64_t work_builds_ = 0;          ///< list.builds() the working copy belongs to
  std::vector<double> last_fn_;
  std::vector<Vec3> last_ft_;
  std::vector<Vec3> last_vt_;              ///< the v_t each recorded contact's law used
  std::vector<unsigned char> last_slid_;   ///< whether it slid
  bool recorded_ = false;  ///< the last compute() kept last_fn_, last_ft_, last_vt_, last_slid_
  std::uint64_t computed_builds_ = 0;
  bool computed_ = false;
};

}  // namespace mesopart
