#include "mesopart/fibres/fibre_clusters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"
#include "mesopart/fibres/offset_union_find.hpp"

namespace mesopart {

namespace {

constexpr const char* kWhere = "find_fibre_clusters";
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

Image operator-(const Image& a, const Image& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

}  // namespace

FibreClusters find_fibre_clusters(const FibreSet& fibres, const std::vector<FibreContact>& contacts,
                                  double delta) {
  check_fibres(fibres, delta, kWhere);
  const std::size_t n = fibres.size();
  if (n >= kNone) throw Error(fmt::format("{} fibres: too many for 32-bit indices", n), kWhere);
  const Box& box = fibres.box;
  OffsetUnionFind uf(n);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const FibreContact& b = contacts[c];
    if (b.i >= n || b.j >= n || b.i == b.j)
      throw Error(fmt::format("contact {} joins fibres {} and {} of {}", c, b.i, b.j, n), kWhere,
                  "contacts must join two different fibres of the same set (find_fibre_contacts)");
    for (int k = 0; k < 3; ++k)
      if (b.shift[static_cast<std::size_t>(k)] != 0 && !box.periodic(k))
        throw Error(fmt::format("contact {} has an image shift along the bounded axis {}", c,
                                "xyz"[k]),
                    kWhere, "contacts must come from the same box (find_fibre_contacts)");
    uf.bond(b.i, b.j, b.shift);
  }

  FibreClusters out;
  out.cluster_of.assign(n, kNone);
  out.image.assign(n, Image{0, 0, 0});
  std::vector<std::uint32_t> id_of_root(n, kNone);
  std::vector<Image> first_image;  // per cluster: its lowest fibre's image relative to the root
  for (std::size_t f = 0; f < n; ++f) {
    Image image;
    const std::uint32_t root = uf.find(static_cast<std::uint32_t>(f), image);
    if (id_of_root[root] == kNone) {
      id_of_root[root] = static_cast<std::uint32_t>(out.size.size());
      out.size.push_back(0);
      out.wraps.push_back(uf.wraps(root));
      out.spans.push_back({false, false, false});
      first_image.push_back(image);
    }
    const std::uint32_t id = id_of_root[root];
    out.cluster_of[f] = id;
    out.image[f] = image - first_image[id];
    ++out.size[id];
  }

  // Slab criterion on bounded axes: per cluster, does some fibre reach each face?
  std::vector<std::array<unsigned char, 3>> reach(out.n_clusters(), {0, 0, 0});
  for (std::size_t f = 0; f < n; ++f) {
    const Vec3 u = fibres.axis[f] / norm(fibres.axis[f]);
    const double h = fibres.half_segment(f), r = 0.5 * fibres.diameter[f];
    for (int k = 0; k < 3; ++k) {
      if (box.periodic(k)) continue;
      const double extent = h * std::abs(u[k]) + r;
      const double c = fibres.centre[f][k];
      unsigned char& bits = reach[out.cluster_of[f]][static_cast<std::size_t>(k)];
      if (c - extent <= box.lo()[k] + delta) bits |= 1;
      if (c + extent >= box.hi()[k] - delta) bits |= 2;
    }
  }
  for (std::size_t c = 0; c < out.n_clusters(); ++c)
    for (std::size_t k = 0; k < 3; ++k) out.spans[c][k] = reach[c][k] == 3;
  return out;
}

std::vector<char> percolating_fibres(const FibreClusters& clusters, int k) {
  if (k < 0 || k > 2)
    throw Error(fmt::format("axis {} does not exist", k), "percolating_fibres",
                "the axis is 0, 1 or 2 (x, y or z)");
  std::vector<char> flag(clusters.cluster_of.size(), 0);
  for (std::size_t f = 0; f < flag.size(); ++f)
    flag[f] = clusters.percolates(clusters.cluster_of[f], k) ? 1 : 0;
  return flag;
}

FibreNetworkSummary summarize_fibre_network(const FibreClusters& clusters,
                                            std::size_t n_contacts) {
  FibreNetworkSummary s;
  s.fibres = clusters.cluster_of.size();
  s.contacts = n_contacts;
  s.clusters = clusters.n_clusters();
  if (s.fibres == 0) return s;
  const double n = static_cast<double>(s.fibres);
  std::size_t largest = 0;
  for (std::size_t c = 1; c < s.clusters; ++c)
    if (clusters.size[c] > clusters.size[largest]) largest = c;
  s.largest_fraction = clusters.size[largest] / n;
  // Integer sums: exact, whatever the cluster order.
  std::uint64_t sum = 0, sum2 = 0;
  for (std::size_t c = 0; c < s.clusters; ++c) {
    if (c == largest) continue;
    const std::uint64_t size = clusters.size[c];
    sum += size;
    sum2 += size * size;
  }
  s.mean_cluster_size = sum > 0 ? static_cast<double>(sum2) / static_cast<double>(sum) : 0.0;
  s.contacts_per_fibre = 2.0 * static_cast<double>(n_contacts) / n;
  for (std::size_t c = 0; c < s.clusters; ++c)
    for (std::size_t k = 0; k < 3; ++k) {
      s.wraps[k] = s.wraps[k] || clusters.wraps[c][k];
      s.spans[k] = s.spans[k] || clusters.spans[c][k];
    }
  return s;
}

FibreNetwork analyse_fibre_network(const FibreSet& fibres, double delta) {
  FibreNetwork net;
  net.contacts = find_fibre_contacts(fibres, delta);
  net.clusters = find_fibre_clusters(fibres, net.contacts, delta);
  net.summary = summarize_fibre_network(net.clusters, net.contacts.size());
  return net;
}

}  // namespace mesopart
