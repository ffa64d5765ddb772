// Union-find over fibres that also knows where each fibre's periodic copy sits: every node keeps
// its image offset relative to its parent, so the sum along the path is its image relative to the
// root. A bond that joins two fibres already in one cluster with mismatching images closes a loop
// that winds around the box: the cluster wraps along the axes where the mismatch is non-zero.
// The cluster analysis (fibre_clusters) and the one-pass threshold (first_wrapping) share it.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"

namespace mesopart {

class OffsetUnionFind {
 public:
  explicit OffsetUnionFind(std::size_t n = 0) {
    for (std::size_t i = 0; i < n; ++i) add();
  }
  /// A new singleton (the next index).
  void add() {
    parent_.push_back(static_cast<std::uint32_t>(parent_.size()));
    size_.push_back(1);
    offset_.push_back({0, 0, 0});
    wraps_.push_back({false, false, false});
  }

  /// The root of x; `image` gets x's image relative to it. Compresses the path (every node on
  /// it then points at the root with its offset relative to the root).
  std::uint32_t find(std::uint32_t x, Image& image) {
    std::uint32_t root = x;
    Image sum{0, 0, 0};
    while (parent_[root] != root) {
      sum = plus(sum, offset_[root]);
      root = parent_[root];
    }
    Image rest = sum;
    for (std::uint32_t y = x; y != root;) {
      const std::uint32_t next = parent_[y];
      const Image own = offset_[y];
      parent_[y] = root;
      offset_[y] = rest;
      rest = minus(rest, own);
      y = next;
    }
    image = sum;
    return root;
  }

  /// Bond: the copy of j at image (image of i) + shift touches i. Returns the winding of the
  /// loop it closes when i and j were already one cluster ({0,0,0} otherwise, or for a loop that
  /// does not wind).
  Image bond(std::uint32_t i, std::uint32_t j, const Image& shift) {
    Image oi, oj;
    const std::uint32_t ri = find(i, oi), rj = find(j, oj);
    // In ri's frame j should sit at oi + shift; it sits at oj relative to rj.
    const Image mismatch = minus(plus(oi, shift), oj);
    if (ri == rj) {
      for (std::size_t k = 0; k < 3; ++k) wraps_[ri][k] = wraps_[ri][k] || mismatch[k] != 0;
      return mismatch;
    }
    // Union by size; the attached root's offset puts j where the bond says.
    std::uint32_t big = ri, small = rj;
    Image small_offset = mismatch;  // rj relative to ri
    if (size_[ri] < size_[rj]) {
      big = rj;
      small = ri;
      small_offset = minus(Image{0, 0, 0}, mismatch);
    }
    parent_[small] = big;
    offset_[small] = small_offset;
    size_[big] += size_[small];
    for (std::size_t k = 0; k < 3; ++k) wraps_[big][k] = wraps_[big][k] || wraps_[small][k];
    return {0, 0, 0};
  }

  /// Whether the cluster of `root` wraps along x, y, z.
  const std::array<bool, 3>& wraps(std::uint32_t root) const { return wraps_[root]; }

 private:
  static Image plus(const Image& a, const Image& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
  static Image minus(const Image& a, const Image& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

  std::vector<std::uint32_t> parent_, size_;
  std::vector<Image> offset_;
  std::vector<std::array<bool, 3>> wraps_;
};

}  // namespace mesopart
