// Fibre clusters: the connected components of the contact network (fibres/fibre_contacts), and
// whether each one percolates — wraps a periodic axis, or spans a bounded one between two
// electrode faces.
//
// Wrapping (periodic axes). Union-find carries for every fibre its integer image offset
// relative to its tree's root, accumulated along the bonds' shifts. A bond i-j with shift s
// says: with i at image o_i, the copy of j that touches it is at image o_i + s. A bond between
// two fibres already in one cluster whose offsets disagree, w = o_i + s - o_j != 0, closes a loop
// that winds w times around the box: the cluster WRAPS along every axis where w_k != 0. This is
// the percolation criterion of a periodic box (an infinite cluster of the periodic tiling);
// "touches both faces" means nothing there, since every face is glued to the opposite one.
//
// Spanning (bounded axes, the slab criterion). Electrodes cover the faces box.lo[k] and
// box.hi[k]; a fibre touches one when its lowest point (segment end minus D/2) lies within
// delta of lo[k], or its highest point within delta of hi[k]. A cluster SPANS axis k when it
// holds a fibre touching each (possibly the same fibre).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

struct FibreClusters {
  /// Per fibre: its cluster, numbered 0, 1, ... in the order of each cluster's lowest fibre
  /// index (so fibre 0 is in cluster 0; the numbering does not depend on the contact order).
  std::vector<std::uint32_t> cluster_of;
  /// Per fibre: an image offset that unwraps its cluster, relative to the cluster's lowest
  /// fibre: folded centre + image * box lengths, over the cluster, is a connected copy (along
  /// a spanning tree of the bonds; in a wrapping cluster the loops that wind cannot all close).
  std::vector<Image> image;
  /// Per cluster: number of fibres.
  std::vector<std::uint32_t> size;
  /// Per cluster: wraps periodic axis x, y, z (always false on bounded axes).
  std::vector<std::array<bool, 3>> wraps;
  /// Per cluster: spans bounded axis x, y, z between the electrode faces (always false on
  /// periodic axes).
  std::vector<std::array<bool, 3>> spans;

  std::size_t n_clusters() const { return size.size(); }
  /// Whether cluster c percolates along axis k: wraps it (periodic) or spans it (bounded).
  bool percolates(std::size_t c, int k) const {
    return wraps[c][static_cast<std::size_t>(k)] || spans[c][static_cast<std::size_t>(k)];
  }
};

/// The clusters of fibres bonded by contacts (from find_fibre_contacts, in any order; i and j
/// may come in either order). delta is the electrode distance of the slab criterion (the same
/// connectivity distance the contacts were found with). Throws Error on a contact naming a
/// fibre out of range or itself, or with a non-zero shift along a bounded axis. O(N + C).
FibreClusters find_fibre_clusters(const FibreSet& fibres, const std::vector<FibreContact>& contacts,
                                  double delta);

/// Per fibre: 1 when its cluster percolates along axis k (0, 1, 2: wraps it if periodic, spans
/// it if bounded), else 0. What the conductance solve keeps (the rest carries no current).
std::vector<char> percolating_fibres(const FibreClusters& clusters, int k);

/// One line of a percolation study: the network of one configuration in numbers.
struct FibreNetworkSummary {
  std::size_t fibres = 0;
  std::size_t contacts = 0;  ///< bonds, images counted separately
  std::size_t clusters = 0;
  /// Size of the largest cluster / fibres (0 with no fibres).
  double largest_fraction = 0.0;
  /// Weight-average size of the clusters OTHER than the largest, sum s^2 / sum s: the
  /// percolation susceptibility, which peaks at the threshold (including the largest cluster
  /// it would grow with the system above it). One largest cluster is left out (the lowest
  /// numbered among equals); 0 when no other cluster exists.
  double mean_cluster_size = 0.0;
  /// 2 contacts / fibres (0 with no fibres).
  double contacts_per_fibre = 0.0;
  /// Some cluster wraps periodic axis k.
  std::array<bool, 3> wraps{false, false, false};
  /// Some cluster spans bounded axis k.
  std::array<bool, 3> spans{false, false, false};
};

FibreNetworkSummary summarize_fibre_network(const FibreClusters& clusters,
                                            std::size_t n_contacts);

/// Contacts, clusters and summary of one configuration, in one call.
struct FibreNetwork {
  std::vector<FibreContact> contacts;
  FibreClusters clusters;
  FibreNetworkSummary summary;
};
FibreNetwork analyse_fibre_network(const FibreSet& fibres, double delta);

}  // namespace mesopart
