#include "mesopart/interactions/granular/contact_history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <tuple>

#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"

namespace mesopart {

namespace {

constexpr std::uint32_t kStateVersion = 1;

// A history value worth keeping: any bit set. -0.0 counts, so that a remap or a resume
// restores every value exactly, sign of zero included.
bool active(const Vec3& xi) {
  return xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0 || std::signbit(xi.x) || std::signbit(xi.y) ||
         std::signbit(xi.z);
}

std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t hash_key(std::int64_t lo, std::int64_t hi, std::int64_t row_is_high) {
  return mix(static_cast<std::uint64_t>(lo) * 0x9e3779b97f4a7c15ULL ^
             mix(static_cast<std::uint64_t>(hi) + static_cast<std::uint64_t>(row_is_high)));
}

bool same_key(const ContactHistoryRecord& a, std::int64_t lo, std::int64_t hi,
              std::int64_t row_is_high) {
  return a.tag_lo == lo && a.tag_hi == hi && a.row_is_high == row_is_high;
}

auto key_of(const ContactHistoryRecord& r) {
  return std::tie(r.tag_lo, r.tag_hi, r.row_is_high);
}

// The canonical record of entry (tag_i, tag_j) holding xi in that entry's orientation.
ContactHistoryRecord canonical(std::int64_t tag_i, std::int64_t tag_j, const Vec3& xi) {
  ContactHistoryRecord r;
  const bool flip = tag_i > tag_j;
  r.tag_lo = flip ? tag_j : tag_i;
  r.tag_hi = flip ? tag_i : tag_j;
  r.row_is_high = flip ? 1 : 0;
  r.xi = flip ? -xi : xi;
  return r;
}

}  // namespace

void ContactHistory::insert(const ContactHistoryRecord& record) {
  const std::size_t mask = table_.size() - 1;
  std::size_t s = hash_key(record.tag_lo, record.tag_hi, record.row_is_high) & mask;
  while (table_[s].used) {
    if (same_key(table_[s].record, record.tag_lo, record.tag_hi, record.row_is_high))
      return;  // first one wins
    s = (s + 1) & mask;
  }
  table_[s].record = record;
  table_[s].used = true;
  ++table_count_;
}

Vec3 ContactHistory::lookup(std::int64_t tag_i, std::int64_t tag_j) const {
  if (table_count_ == 0) return {};
  const bool flip = tag_i > tag_j;
  const std::int64_t lo = flip ? tag_j : tag_i;
  const std::int64_t hi = flip ? tag_i : tag_j;
  const std::size_t mask = table_.size() - 1;
  // This entry's own orientation first (a full list keeps both rows' values), then the
  // other one (a half list moved the pair to the partner's row).
  const std::int64_t own = flip ? 1 : 0;
  for (const std::int64_t row_is_high : {own, 1 - own}) {
    std::size_t s = hash_key(lo, hi, row_is_high) & mask;
    while (table_[s].used) {
      if (same_key(table_[s].record, lo, hi, row_is_high))
        return flip ? -table_[s].record.xi : table_[s].record.xi;
      s = (s + 1) & mask;
    }
  }
  return {};
}

namespace {

// Index of the row of each tag: a dense table when the tags span a small range (the usual
// 0..N-1 or 1..N), else a sorted list searched by bisection.
class RowOfTag {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  explicit RowOfTag(const std::vector<std::int64_t>& row_tag) {
    if (row_tag.empty()) return;
    const auto [lo, hi] = std::minmax_element(row_tag.begin(), row_tag.end());
    min_ = *lo;
    const auto span = static_cast<std::uint64_t>(*hi) - static_cast<std::uint64_t>(*lo);
    if (span < 4 * static_cast<std::uint64_t>(row_tag.size()) + 1024) {
      dense_.assign(span + 1, kNone);
      for (std::size_t r = row_tag.size(); r-- > 0;)  // the first row of a tag wins
        dense_[static_cast<std::uint64_t>(row_tag[r]) - static_cast<std::uint64_t>(min_)] =
            static_cast<std::uint32_t>(r);
    } else {
      sorted_.reserve(row_tag.size());
      for (std::size_t r = 0; r < row_tag.size(); ++r)
        sorted_.emplace_back(row_tag[r], static_cast<std::uint32_t>(r));
      std::sort(sorted_.begin(), sorted_.end());
    }
  }
  std::uint32_t operator()(std::int64_t tag) const {
    if (!dense_.empty()) {
      const auto d = static_cast<std::uint64_t>(tag) - static_cast<std::uint64_t>(min_);
      return tag >= min_ && d < dense_.size() ? dense_[d] : kNone;
    }
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(),
                                     std::pair<std::int64_t, std::uint32_t>{tag, 0});
    return it != sorted_.end() && it->first == tag ? it->second : kNone;
  }

 private:
  std::int64_t min_ = 0;
  std::vector<std::uint32_t> dense_;
  std::vector<std::pair<std::int64_t, std::uint32_t>> sorted_;
};

}  // namespace

void ContactHistory::remap(const ParticleData& p, const NeighborList& list) {
  // The old layout and values, by tag.
  const std::vector<std::uint32_t> old_offsets = std::move(offsets_);
  const std::vector<std::int64_t> old_row_tag = std::move(row_tag_);
  const std::vector<std::int64_t> old_neighbor_tag = std::move(neighbor_tag_);
  const std::vector<Vec3> old_xi = std::move(xi_);
  const RowOfTag old_row(old_row_tag);
  // The first active value of old row r with neighbour `tag`.
  auto find_in_row = [&](std::uint32_t r, std::int64_t tag, Vec3& out) {
    if (r == RowOfTag::kNone) return false;
    for (std::uint32_t k = old_offsets[r]; k < old_offsets[r + 1]; ++k)
      if (old_neighbor_tag[k] == tag && active(old_xi[k])) {
        out = old_xi[k];
        return true;
      }
    return false;
  };

  const std::size_t rows = list.rows();
  const std::uint32_t* nbr = list.flat().data();
  const std::int64_t* tag = p.tag.data();
  offsets_ = list.offsets();
  row_tag_.assign(tag, tag + rows);
  neighbor_tag_.resize(list.n_pairs());
  xi_.assign(list.n_pairs(), Vec3{});
  const bool any_old = !old_xi.empty();
  // Rows are independent and read the old data only: any thread count gives the same values.
#pragma omp parallel for schedule(static) if (rows >= kParallelMinimum)
  for (std::size_t i = 0; i < rows; ++i) {
    const std::int64_t a = tag[i];
    const std::uint32_t row_a = any_old ? old_row(a) : RowOfTag::kNone;
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const std::int64_t b = tag[nbr[k]];
      neighbor_tag_[k] = b;
      if (!any_old) continue;
      Vec3 v;
      if (find_in_row(row_a, b, v))
        xi_[k] = v;  // this entry's own orientation
      else if (find_in_row(old_row(b), a, v))
        xi_[k] = -v;  // the pair was listed in the partner's row
    }
  }
}

void ContactHistory::sync(const ParticleData& p, const NeighborList& list) {
  const bool rebuilt = !synced_ || list.builds() != synced_builds_ || list.n_pairs() != xi_.size();
  if (!rebuilt && !pending_) return;
  if (pending_) {
    // A loaded state: start from an empty layout and look every entry up in the table.
    xi_.clear();
    offsets_.clear();
    row_tag_.clear();
    neighbor_tag_.clear();
    remap(p, list);
    const std::size_t rows = list.rows();
#pragma omp parallel for schedule(static) if (rows >= kParallelMinimum)
    for (std::size_t i = 0; i < rows; ++i)
      for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k)
        xi_[k] = lookup(row_tag_[i], neighbor_tag_[k]);
    table_.clear();
    table_count_ = 0;
    pending_ = false;
  } else {
    remap(p, list);
  }
  synced_ = true;
  synced_builds_ = list.builds();
}

std::size_t ContactHistory::n_active() const {
  if (pending_) return table_count_;
  std::size_t n = 0;
  for (const Vec3& xi : xi_) n += active(xi);
  return n;
}

Vec3 ContactHistory::find(std::int64_t tag_a, std::int64_t tag_b) const {
  if (pending_) return lookup(tag_a, tag_b);
  for (std::size_t i = 0; i < row_tag_.size(); ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      if (row_tag_[i] == tag_a && neighbor_tag_[k] == tag_b) return xi_[k];
      if (row_tag_[i] == tag_b && neighbor_tag_[k] == tag_a) return -xi_[k];
    }
  return {};
}

std::vector<ContactHistoryRecord> ContactHistory::records() const {
  std::vector<ContactHistoryRecord> out;
  if (pending_) {
    out.reserve(table_count_);
    for (const Slot& s : table_)
      if (s.used) out.push_back(s.record);
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return key_of(a) < key_of(b); });
    return out;
  }
  for (std::size_t i = 0; i < row_tag_.size(); ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k)
      if (active(xi_[k])) out.push_back(canonical(row_tag_[i], neighbor_tag_[k], xi_[k]));
  // Stable, then unique: of two entries with one key (one row) the first in list order stays,
  // as in the remap (find_in_row), so a resume sees exactly what a rebuild would.
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return key_of(a) < key_of(b); });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const auto& a, const auto& b) { return key_of(a) == key_of(b); }),
            out.end());
  return out;
}

void ContactHistory::save_state(ByteWriter& w) const {
  w.put(kStateVersion);
  w.put_vector(records());
}

void ContactHistory::load_state(ByteReader& r) {
  const auto version = r.get<std::uint32_t>();
  if (version != kStateVersion)
    throw Error(
        fmt::format("contact history state has version {}, expected {}", version, kStateVersion),
        "checkpoint", "the checkpoint was written by another version of mesopart");
  const auto records = r.get_vector<ContactHistoryRecord>();
  table_.assign(std::bit_ceil(std::max<std::size_t>(16, 2 * records.size())), Slot{});
  table_count_ = 0;
  for (const ContactHistoryRecord& rec : records) {
    if (rec.tag_lo > rec.tag_hi || (rec.row_is_high != 0 && rec.row_is_high != 1))
      throw Error("contact history state is corrupt", "checkpoint",
                  "the file was truncated or written by another version");
    insert(rec);
  }
  pending_ = true;
}

void ContactHistory::clear() {
  xi_.assign(xi_.size(), Vec3{});
  table_.clear();
  table_count_ = 0;
  pending_ = false;
}

}  // namespace mesopart
