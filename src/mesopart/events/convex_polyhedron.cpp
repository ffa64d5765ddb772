#include "mesopart/events/convex_polyhedron.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr const char* kWhere = "ConvexPolyhedron";

/// Two unit vectors along one line (same or opposite sense).
bool parallel(const Vec3& a, const Vec3& b) {
  return norm2(cross(a, b)) < 1e-20;
}

/// Two unit vectors u, w with (u, w, n) right-handed, for a unit n.
std::array<Vec3, 2> plane_basis(const Vec3& n) {
  const Vec3 helper = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = cross(helper, n) / norm(cross(helper, n));
  return {u, cross(n, u)};
}

}  // namespace

std::vector<int> convex_hull_2d(const std::vector<std::array<double, 2>>& points, double eps) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  if (order.size() < 2) return order;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return points[a][0] < points[b][0] ||
           (points[a][0] == points[b][0] && points[a][1] < points[b][1]);
  });
  // A left turn o -> a -> b of height more than eps above the line o-a.
  auto turns_left = [&](int o, int a, int b) {
    const double ax = points[a][0] - points[o][0], ay = points[a][1] - points[o][1];
    const double bx = points[b][0] - points[o][0], by = points[b][1] - points[o][1];
    const double length = std::hypot(ax, ay);
    return ax * by - ay * bx > eps * length;
  };
  std::vector<int> hull(2 * order.size());
  std::size_t k = 0;
  for (const int p : order) {  // lower chain
    while (k >= 2 && !turns_left(hull[k - 2], hull[k - 1], p)) --k;
    hull[k++] = p;
  }
  const std::size_t lower_size = k + 1;
  for (auto it = order.rbegin() + 1; it != order.rend(); ++it) {  // upper chain
    while (k >= lower_size && !turns_left(hull[k - 2], hull[k - 1], *it)) --k;
    hull[k++] = *it;
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

ConvexPolyhedron ConvexPolyhedron::cube(double edge) {
  if (!(edge > 0.0) || !std::isfinite(edge))
    throw Error("cube edge must be positive and finite, got " + std::to_string(edge), kWhere);
  const double h = 0.5 * edge;
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back({(k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h});
  ConvexPolyhedron cube = from_vertices(corners);
  // The centroid of the symmetric input is zero; take round-off of the tetrahedron sums out.
  for (Vec3& v : cube.vertices_)
    for (int d = 0; d < 3; ++d) v[d] = v[d] > 0.0 ? h : -h;
  for (PolyhedronFace& f : cube.faces_) f.offset = h;
  cube.input_centroid_ = {};
  return cube;
}

ConvexPolyhedron ConvexPolyhedron::from_vertices(std::span<const Vec3> input) {
  if (input.size() < 4)
    throw Error("a polyhedron needs at least 4 points, got " + std::to_string(input.size()),
                kWhere);
  Vec3 mean;
  for (const Vec3& p : input) {
    if (!is_finite(p)) throw Error("polyhedron point is not finite", kWhere);
    mean += p / static_cast<double>(input.size());
  }
  double scale = 0.0;
  for (const Vec3& p : input) scale = std::max(scale, norm(p - mean));
  if (!(scale > 0.0)) throw Error("all polyhedron points coincide", kWhere);
  const double eps = 1e-10 * scale;

  std::vector<Vec3> points;  // duplicates dropped
  for (const Vec3& p : input)
    if (std::none_of(points.begin(), points.end(),
                     [&](const Vec3& q) { return norm(p - q) <= eps; }))
      points.push_back(p);
  const int n = static_cast<int>(points.size());

  // Every plane through three points with all points on one side is a face plane.
  struct Plane {
    Vec3 normal;
    double offset;
  };
  std::vector<Plane> planes;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Vec3 c = cross(points[j] - points[i], points[k] - points[i]);
        if (norm(c) <= eps * scale) continue;  // (nearly) collinear triple
        Vec3 normal = c / norm(c);
        double offset = dot(normal, points[i]);
        bool any_above = false, any_below = false;
        for (const Vec3& p : points) {
          const double side = dot(normal, p) - offset;
          any_above = any_above || side > eps;
          any_below = any_below || side < -eps;
        }
        if (any_above && any_below) continue;
        if (!any_above && !any_below)
          throw Error("polyhedron points are coplanar: the hull has no volume", kWhere,
                      "give at least 4 points not in one plane");
        if (any_above) {
          normal = -normal;
          offset = -offset;
        }
        const bool known = std::any_of(planes.begin(), planes.end(), [&](const Plane& q) {
          return norm(q.normal - normal) < 1e-8 && std::abs(q.offset - offset) <= eps;
        });
        if (!known) planes.push_back({normal, offset});
      }

  // Each face's corners, counter-clockwise about its normal; corners of faces are the vertices.
  ConvexPolyhedron poly;
  std::vector<int> vertex_of_point(points.size(), -1);
  for (const Plane& plane : planes) {
    std::vector<int> on_plane;
    std::vector<std::array<double, 2>> projected;
    const auto [u, w] = plane_basis(plane.normal);
    for (int p = 0; p < n; ++p)
      if (std::abs(dot(plane.normal, points[p]) - plane.offset) <= eps) {
        on_plane.push_back(p);
        projected.push_back({dot(u, points[p]), dot(w, points[p])});
      }
    PolyhedronFace face{plane.normal, plane.offset, {}};
    for (const int h : convex_hull_2d(projected, eps)) {
      int& vertex = vertex_of_point[on_plane[h]];
      if (vertex < 0) {
        vertex = static_cast<int>(poly.vertices_.size());
        poly.vertices_.push_back(points[on_plane[h]]);
      }
      face.vertex_loop.push_back(vertex);
    }
    if (face.vertex_loop.size() >= 3) poly.faces_.push_back(std::move(face));
  }
  if (poly.faces_.size() < 4) throw Error("polyhedron hull has fewer than 4 faces", kWhere);
  poly.finish();
  return poly;
}

void ConvexPolyhedron::finish() {
  // Volume and centroid from tetrahedra (inside point, face fan triangle).
  Vec3 inside;
  for (const Vec3& v : vertices_) inside += v / static_cast<double>(vertices_.size());
  auto for_each_tetrahedron = [&](auto&& visit) {
    for (const PolyhedronFace& f : faces_)
      for (std::size_t k = 1; k + 1 < f.vertex_loop.size(); ++k)
        visit(vertices_[f.vertex_loop[0]], vertices_[f.vertex_loop[k]],
              vertices_[f.vertex_loop[k + 1]]);
  };
  double volume = 0.0;
  Vec3 moment;
  for_each_tetrahedron([&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const double v = dot(a - inside, cross(b - inside, c - inside)) / 6.0;
    volume += v;
    moment += v * (inside + a + b + c) / 4.0;
  });
  if (!(volume > 0.0)) throw Error("polyhedron has no volume", kWhere);
  const Vec3 centroid = moment / volume;
  for (Vec3& v : vertices_) v -= centroid;
  for (PolyhedronFace& f : faces_) f.offset -= dot(f.normal, centroid);
  inside -= centroid;
  input_centroid_ += centroid;
  volume_ = volume;

  // Second moments about the com: for a tetrahedron of volume V and corners p_k,
  // integral x x^T dV = V / 20 (sum_k p_k p_k^T + s s^T), s = sum_k p_k.
  Mat3 second;
  for_each_tetrahedron([&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const double v = dot(a - inside, cross(b - inside, c - inside)) / 6.0;
    Mat3 t;
    for (const Vec3& p : {inside, a, b, c}) t.add_outer(p, p);
    const Vec3 s = inside + a + b + c;
    t.add_outer(s, s);
    second += t * (v / 20.0);
  });
  const double tr = second.trace();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      unit_mass_inertia_(i, j) = ((i == j ? tr : 0.0) - second(i, j)) / volume_;

  edges_.clear();
  for (const PolyhedronFace& f : faces_)
    for (std::size_t k = 0; k < f.vertex_loop.size(); ++k) {
      const int a = f.vertex_loop[k], b = f.vertex_loop[(k + 1) % f.vertex_loop.size()];
      const std::array<int, 2> edge{std::min(a, b), std::max(a, b)};
      if (std::find(edges_.begin(), edges_.end(), edge) == edges_.end()) edges_.push_back(edge);
    }
  edge_directions_.clear();
  for (const auto& [a, b] : edges_) {
    const Vec3 d = (vertices_[b] - vertices_[a]) / norm(vertices_[b] - vertices_[a]);
    if (std::none_of(edge_directions_.begin(), edge_directions_.end(),
                     [&](const Vec3& e) { return parallel(e, d); }))
      edge_directions_.push_back(d);
  }
  face_axes_.clear();
  for (const PolyhedronFace& f : faces_)
    if (std::none_of(face_axes_.begin(), face_axes_.end(),
                     [&](const Vec3& e) { return parallel(e, f.normal); }))
      face_axes_.push_back(f.normal);

  circumradius_ = 0.0;
  for (const Vec3& v : vertices_) circumradius_ = std::max(circumradius_, norm(v));
  inradius_ = faces_.front().offset;
  for (const PolyhedronFace& f : faces_) inradius_ = std::min(inradius_, f.offset);
}

const Vec3& ConvexPolyhedron::support(const Vec3& direction) const {
  std::size_t best = 0;
  double best_height = dot(vertices_[0], direction);
  for (std::size_t k = 1; k < vertices_.size(); ++k) {
    const double height = dot(vertices_[k], direction);
    if (height > best_height) {
      best_height = height;
      best = k;
    }
  }
  return vertices_[best];
}

}  // namespace mesopart
