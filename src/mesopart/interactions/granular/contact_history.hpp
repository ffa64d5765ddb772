// ContactHistory: the tangential spring elongation xi of every granular contact, one Vec3 per
// entry of the neighbour list (aligned with list.flat()). Indices change at every list build
// and spatial sort, so across a rebuild and a checkpoint the history is carried by the pair
// of TAGS (ghosts carry their source's tag), never by index.
#pragma once
#include <cstdint>
#include <vector>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// Canonical form of one contact's history, as kept across rebuilds and written to a
/// checkpoint. xi is "the lower tag relative to the higher" (an entry (i, j) with
/// tag_i > tag_j holds -xi). `row_is_high` says from which row the value came: 0 when the
/// list row belonged to tag_lo, 1 when to tag_hi. A half list holds each pair once, so only
/// one of the two exists; a full list holds both rows, whose histories differ in the last
/// bits, and keeping both lets every row get its own value back. Padding-free, so the bytes
/// written are fully defined.
struct ContactHistoryRecord {
  std::int64_t tag_lo = 0;
  std::int64_t tag_hi = 0;
  std::int64_t row_is_high = 0;
  Vec3 xi;
};

class ContactHistory {
 public:
  /// Aligns the history with `list`. When the list was rebuilt since the last call (its
  /// builds() count or its size changed) or a checkpoint was loaded, the old values are
  /// remapped by tag pair: every new entry takes the value of its pair (flipping the sign
  /// when the orientation changed); pairs not seen before start at zero. Otherwise a no-op.
  void sync(const ParticleData& p, const NeighborList& list);

  /// xi per list entry, for the pair loop. An entry whose spheres do not overlap is reset to
  /// zero by the pair loop.
  Vec3* data() { return xi_.data(); }
  const Vec3* data() const { return xi_.data(); }
  const std::vector<Vec3>& values() const { return xi_; }
  std::size_t size() const { return xi_.size(); }
  Vec3& operator[](std::size_t k) { return xi_[k]; }
  const Vec3& operator[](std::size_t k) const { return xi_[k]; }

  /// Entries with a nonzero history (a contact that has carried a tangential spring).
  std::size_t n_active() const;
  /// The history of the contact between tags a and b as "a relative to b" (zero when there
  /// is none), looked up through the tags recorded at the last sync. For tests and
  /// diagnostics: a linear search.
  Vec3 find(std::int64_t tag_a, std::int64_t tag_b) const;

  /// The active contacts in canonical form, sorted by (tag_lo, tag_hi, row_is_high): what
  /// save_state writes (pending ones, when a loaded state has not been applied yet).
  std::vector<ContactHistoryRecord> records() const;

  /// Writes records(). Bit-exact: a resumed run restores every value as it was.
  void save_state(ByteWriter& w) const;
  /// Reads a saved state and keeps it pending: the next sync applies it to whatever list it
  /// is given (Simulation rebuilds the list after a resume), by tag pair.
  void load_state(ByteReader& r);

  /// Forgets everything (all entries zero at the next sync).
  void clear();

 private:
  void insert(const ContactHistoryRecord& record);
  /// The loaded table's value for the entry (tag_i, tag_j) in that entry's orientation, or
  /// zero.
  Vec3 lookup(std::int64_t tag_i, std::int64_t tag_j) const;
  /// The remap after a rebuild: a new entry (a, b) looks in the old row of tag a for
  /// neighbour b (its own orientation), then in the old row of b for a (flipped). Rows are
  /// short and, after a spatial sort, near their old place in memory: far fewer cache misses
  /// than a table of all contacts. Inactive entries are skipped, so the result is the one a
  /// save_state/load_state round trip gives (records() drops them too).
  void remap(const ParticleData& p, const NeighborList& list);

  std::vector<Vec3> xi_;
  // The list layout the values belong to: row offsets, the tag of every row and of every
  // entry's neighbour, recorded at the last remap (the particle indices they came from are
  // gone after a rebuild).
  std::vector<std::uint32_t> offsets_;
  std::vector<std::int64_t> row_tag_, neighbor_tag_;

  // A loaded state until the next sync: open-addressing hash table (linear probing) over
  // (tag_lo, tag_hi, row_is_high).
  struct Slot {
    ContactHistoryRecord record;
    bool used = false;
  };
  std::vector<Slot> table_;
  std::size_t table_count_ = 0;
  bool pending_ = false;

  bool synced_ = false;
  std::uint64_t synced_builds_ = 0;
};

}  // namespace mesopart
