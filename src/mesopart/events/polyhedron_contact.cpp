#include "mesopart/events/polyhedron_contact.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

/// A fixed-capacity scratch array, in place when the capacity is at most N, else on the heap:
/// the per-vertex scratch of one query, so that a prediction step (two placed bodies, two
/// vertex-motion lists) does not allocate for shapes with at most N vertices (a cube has 8).
/// Not copyable: data_ may point into itself.
template <class T, std::size_t N>
class ScratchArray {
 public:
  explicit ScratchArray(std::size_t capacity)
      : heap_(capacity > N ? capacity : 0),
        data_(capacity > N ? heap_.data() : local_.data()),
        capacity_(capacity) {}
  ScratchArray(const ScratchArray&) = delete;
  ScratchArray& operator=(const ScratchArray&) = delete;
  void push_back(const T& value) {
    assert(size_ < capacity_);
    data_[size_++] = value;
  }
  std::size_t size() const { return size_; }
  const T& operator[](std::size_t k) const { return data_[k]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  std::array<T, N> local_;
  std::vector<T> heap_;
  T* data_;
  std::size_t capacity_;
  std::size_t size_ = 0;
};

/// A shape placed in space: its vertices in the space frame, computed once per query.
struct PlacedBody {
  const ConvexPolyhedron& shape;
  Mat3 rotation;  // body -> space
  Vec3 centre;
  ScratchArray<Vec3, 16> vertices;

  PlacedBody(const ConvexPolyhedron& s, const BodyPose& pose)
      : shape(s),
        rotation(to_rotation_matrix(pose.orientation)),
        centre(pose.position),
        vertices(s.vertices().size()) {
    for (const Vec3& v : s.vertices()) vertices.push_back(centre + mat_vec(rotation, v));
  }
  Vec3 to_space_direction(const Vec3& d) const { return mat_vec(rotation, d); }
  std::array<double, 2> interval(const Vec3& axis) const {
    double lo = dot(vertices[0], axis), hi = lo;
    for (std::size_t k = 1; k < vertices.size(); ++k) {
      const double h = dot(vertices[k], axis);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    return {lo, hi};
  }
  const Vec3& support(const Vec3& direction) const {
    std::size_t best = 0;
    double best_height = dot(vertices[0], direction);
    for (std::size_t k = 1; k < vertices.size(); ++k) {
      const double h = dot(vertices[k], direction);
      if (h > best_height) {
        best_height = h;
        best = k;
      }
    }
    return vertices[best];
  }
};

AxisSeparation axis_test(const PlacedBody& a, const PlacedBody& b) {
  AxisSeparation best;
  best.separation = -std::numeric_limits<double>::infinity();
  auto try_axis = [&](const Vec3& axis) {
    const auto [a_lo, a_hi] = a.interval(axis);
    const auto [b_lo, b_hi] = b.interval(axis);
    const double gap_forward = b_lo - a_hi, gap_backward = a_lo - b_hi;
    const double gap = std::max(gap_forward, gap_backward);
    if (gap > best.separation) {
      best.separation = gap;
      best.axis = gap_forward >= gap_backward ? axis : -axis;
    }
  };
  // Face axes first: an edge x edge axis replaces one only when strictly better, so face
  // contacts report a face normal.
  for (const Vec3& n : a.shape.face_axes()) try_axis(a.to_space_direction(n));
  for (const Vec3& n : b.shape.face_axes()) try_axis(b.to_space_direction(n));
  for (const Vec3& ea : a.shape.edge_directions()) {
    const Vec3 ea_space = a.to_space_direction(ea);
    for (const Vec3& eb : b.shape.edge_directions()) {
      const Vec3 c = cross(ea_space, b.to_space_direction(eb));
      const double length = norm(c);
      if (length > 1e-9) try_axis(c / length);  // parallel edges give no axis
    }
  }
  best.overlapping = best.separation < 0.0;
  return best;
}

/// The closest points of segments p0-p1 and q0-q1 (Ericson, Real-Time Collision Detection 5.1.9).
std::array<Vec3, 2> closest_points_of_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                               const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = norm2(d1), e = norm2(d2), f = dot(d2, r);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) return {p0, q0};
  if (a <= 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, r);
    if (e <= 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {p0 + d1 * s, q0 + d2 * t};
}

/// The distance from x to face f of a placed body when x projects inside the face, else +inf
/// (then an edge pair is closer).
double point_face_distance(const Vec3& x, const PlacedBody& body, const PolyhedronFace& face) {
  const Vec3 n = body.to_space_direction(face.normal);
  const std::size_t m = face.vertex_loop.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Vec3& p = body.vertices[face.vertex_loop[k]];
    const Vec3& q = body.vertices[face.vertex_loop[(k + 1) % m]];
    if (dot(cross(q - p, x - p), n) < 0.0) return std::numeric_limits<double>::infinity();
  }
  return std::abs(dot(x - body.vertices[face.vertex_loop[0]], n));
}

// --- GJK on the Minkowski difference A - B ---------------------------------------------------

struct SimplexPoint {
  Vec3 w, a, b;  // w = a - b
};

/// Up to 4 support points, kept on the stack (GJK runs thousands of times per prediction loop).
struct Simplex {
  std::array<SimplexPoint, 4> points;
  std::size_t count = 0;
  std::size_t size() const { return count; }
  const SimplexPoint& operator[](std::size_t i) const { return points[i]; }
  void push_back(const SimplexPoint& p) { points[count++] = p; }
  void pop_back() { --count; }
  bool contains(const Vec3& w) const {
    for (std::size_t i = 0; i < count; ++i)
      if (points[i].w == w) return true;
    return false;
  }
};

struct SimplexClosest {
  Vec3 v;                           // the point of the simplex hull closest to the origin
  std::array<double, 4> weights{};  // barycentric, per simplex point
  unsigned mask = 0;                // the points with non-zero weight
};

/// The closest point to the origin of the hull of up to 4 points, by Johnson's criterion: the
/// minimum-norm point over the subsets whose affine-hull closest point has positive weights.
SimplexClosest closest_on_simplex(const Simplex& s) {
  const unsigned n = static_cast<unsigned>(s.size());
  SimplexClosest best;
  double best_norm2 = std::numeric_limits<double>::infinity();
  for (unsigned mask = 1; mask < (1u << n); ++mask) {
    std::array<int, 4> idx{};
    int k = 0;
    for (unsigned i = 0; i < n; ++i)
      if (mask & (1u << i)) idx[k++] = static_cast<int>(i);
    // x = y0 + sum_i l_i (y_i - y0); the normal equations G l = -(y_i - y0) . y0.
    const Vec3& y0 = s[idx[0]].w;
    std::array<Vec3, 3> e{};
    for (int i = 1; i < k; ++i) e[i - 1] = s[idx[i]].w - y0;
    std::array<double, 4> lambda{};
    const int m = k - 1;
    if (m == 0) {
      lambda[0] = 1.0;
    } else {
      double g[3][3], rhs[3];
      double diag_product = 1.0;
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) g[i][j] = dot(e[i], e[j]);
        rhs[i] = -dot(e[i], y0);
        diag_product *= g[i][i];
      }
      double sol[3] = {0, 0, 0};
      if (m == 1) {
        if (!(g[0][0] > 0.0)) continue;
        sol[0] = rhs[0] / g[0][0];
      } else if (m == 2) {
        const double det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
        if (!(det > 1e-12 * diag_product)) continue;
        sol[0] = (rhs[0] * g[1][1] - g[0][1] * rhs[1]) / det;
        sol[1] = (g[0][0] * rhs[1] - rhs[0] * g[1][0]) / det;
      } else {
        auto det3 = [](const double(&c)[3][3]) {
          return c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                 c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                 c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
        };
        const double det = det3(g);
        if (!(det > 1e-12 * diag_product)) continue;
        for (int col = 0; col < 3; ++col) {
          double c[3][3];
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) c[i][j] = j == col ? rhs[i] : g[i][j];
          sol[col] = det3(c) / det;
        }
      }
      double rest = 1.0;
      bool inside = true;
      for (int i = 0; i < m; ++i) {
        lambda[i + 1] = sol[i];
        rest -= sol[i];
        inside = inside && sol[i] > 0.0;
      }
      lambda[0] = rest;
      if (!inside || !(rest > 0.0)) continue;
    }
    Vec3 x;
    for (int i = 0; i < k; ++i) x += lambda[i] * s[idx[i]].w;
    const double x2 = norm2(x);
    if (x2 < best_norm2) {  // strict: among equals the smaller (earlier) subset stays
      best_norm2 = x2;
      best.v = x;
      best.mask = mask;
      best.weights = {};
      for (int i = 0; i < k; ++i) best.weights[idx[i]] = lambda[i];
    }
  }
  return best;
}

SeparationDistance gjk(const PlacedBody& a, const PlacedBody& b, double accuracy) {
  const double scale = a.shape.circumradius() + b.shape.circumradius() + norm(b.centre - a.centre);
  auto support = [&](const Vec3& direction) {  // support of A - B along direction
    SimplexPoint p;
    p.a = a.support(direction);
    p.b = b.support(-direction);
    p.w = p.a - p.b;
    return p;
  };
  SeparationDistance result;
  Vec3 towards_b = b.centre - a.centre;
  if (norm2(towards_b) == 0.0) towards_b = {1.0, 0.0, 0.0};
  Simplex simplex;
  simplex.push_back(support(towards_b));
  SimplexClosest closest{simplex[0].w, {1.0, 0.0, 0.0, 0.0}, 1u};
  double lower = 0.0;
  Vec3 lower_direction = towards_b / norm(towards_b);
  for (int iteration = 0; iteration < 64; ++iteration) {
    const Vec3 v = closest.v;
    const double v_norm = norm(v);
    if (v_norm <= 1e-15 * scale) {  // the origin is (numerically) in A - B
      result.overlapping = true;
      break;
    }
    const SimplexPoint w = support(-v);
    const double gap = dot(v, w.w) / v_norm;  // the gap of A and B along -v / |v|
    if (gap > lower) {
      lower = gap;
      lower_direction = -v / v_norm;
    }
    if (v_norm - lower <= accuracy) break;
    if (simplex.contains(w.w)) break;  // no new support point: converged to round-off
    simplex.push_back(w);
    const SimplexClosest next = closest_on_simplex(simplex);
    if (next.mask == (1u << simplex.size()) - 1 && simplex.size() == 4) {
      result.overlapping = true;  // the origin is inside the tetrahedron
      closest = next;
      break;
    }
    if (!(norm2(next.v) < norm2(v))) {  // no progress (round-off): keep the previous simplex
      simplex.pop_back();
      break;
    }
    Simplex kept;
    std::array<double, 4> kept_weights{};
    for (std::size_t i = 0; i < simplex.size(); ++i)
      if (next.mask & (1u << i)) {
        kept_weights[kept.size()] = next.weights[i];
        kept.push_back(simplex[i]);
      }
    simplex = kept;
    closest = {next.v, kept_weights, (1u << simplex.size()) - 1};
  }
  for (std::size_t i = 0; i < simplex.size(); ++i) {
    result.point_a += closest.weights[i] * simplex[i].a;
    result.point_b += closest.weights[i] * simplex[i].b;
  }
  result.upper = result.overlapping ? 0.0 : norm(result.point_b - result.point_a);
  result.lower = result.overlapping ? 0.0 : std::min(lower, result.upper);
  result.direction = lower_direction;
  return result;
}

std::array<Vec3, 2> plane_basis(const Vec3& n) {
  const Vec3 helper = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = cross(helper, n) / norm(cross(helper, n));
  return {u, cross(n, u)};
}

using Point2 = std::array<double, 2>;

double cross_2d(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// The part of convex polygon `subject` inside the convex counter-clockwise polygon `clip`
/// (Sutherland-Hodgman).
std::vector<Point2> clip_polygon(std::vector<Point2> subject, const std::vector<Point2>& clip) {
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Point2& p = clip[e];
    const Point2& q = clip[(e + 1) % clip.size()];
    std::vector<Point2> kept;
    for (std::size_t k = 0; k < subject.size(); ++k) {
      const Point2& s = subject[k];
      const Point2& t = subject[(k + 1) % subject.size()];
      const double side_s = cross_2d(p, q, s), side_t = cross_2d(p, q, t);
      if (side_s >= 0.0) kept.push_back(s);
      if ((side_s >= 0.0) != (side_t >= 0.0)) {
        const double f = side_s / (side_s - side_t);
        kept.push_back({s[0] + f * (t[0] - s[0]), s[1] + f * (t[1] - s[1])});
      }
    }
    subject = std::move(kept);
  }
  return subject;
}

/// The area centroid of a polygon; the vertex mean when it has (almost) no area.
Point2 polygon_centroid(const std::vector<Point2>& polygon) {
  double area2 = 0.0, cx = 0.0, cy = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point2& p = polygon[k];
    const Point2& q = polygon[(k + 1) % polygon.size()];
    const double c = p[0] * q[1] - q[0] * p[1];
    area2 += c;
    cx += (p[0] + q[0]) * c;
    cy += (p[1] + q[1]) * c;
    mx += p[0] / static_cast<double>(polygon.size());
    my += p[1] / static_cast<double>(polygon.size());
  }
  if (std::abs(area2) <= 1e-300) return {mx, my};
  return {cx / (3.0 * area2), cy / (3.0 * area2)};
}

/// The middle of the part of segment s0-s1 inside the convex counter-clockwise polygon, if any.
bool clip_segment_middle(const Point2& s0, const Point2& s1, const std::vector<Point2>& polygon,
                         Point2& middle) {
  double lo = 0.0, hi = 1.0;
  for (std::size_t e = 0; e < polygon.size(); ++e) {
    const Point2& p = polygon[e];
    const Point2& q = polygon[(e + 1) % polygon.size()];
    const double f0 = cross_2d(p, q, s0), f1 = cross_2d(p, q, s1);  // inside where >= 0
    if (f0 < 0.0 && f1 < 0.0) return false;
    if (f0 < 0.0) lo = std::max(lo, f0 / (f0 - f1));
    if (f1 < 0.0) hi = std::min(hi, f0 / (f0 - f1));
  }
  if (lo > hi) return false;
  const double t = 0.5 * (lo + hi);
  middle = {s0[0] + t * (s1[0] - s0[0]), s0[1] + t * (s1[1] - s0[1])};
  return true;
}

/// The middle of the common part of two features (point, segment or polygon) in the plane.
Point2 feature_overlap_middle(const std::vector<Point2>& fa, const std::vector<Point2>& fb) {
  if (fa.size() == 1) return fa[0];
  if (fb.size() == 1) return fb[0];
  Point2 middle;
  if (fa.size() >= 3 && fb.size() >= 3) {
    const std::vector<Point2> common = clip_polygon(fa, fb);
    if (!common.empty()) return polygon_centroid(common);
  } else if (fa.size() == 2 && fb.size() >= 3) {
    if (clip_segment_middle(fa[0], fa[1], fb, middle)) return middle;
  } else if (fb.size() == 2 && fa.size() >= 3) {
    if (clip_segment_middle(fb[0], fb[1], fa, middle)) return middle;
  } else {  // two segments
    const Point2 da{fa[1][0] - fa[0][0], fa[1][1] - fa[0][1]};
    const Point2 db{fb[1][0] - fb[0][0], fb[1][1] - fb[0][1]};
    const double denom = da[0] * db[1] - da[1] * db[0];
    const double la = std::hypot(da[0], da[1]), lb = std::hypot(db[0], db[1]);
    const Point2 r{fb[0][0] - fa[0][0], fb[0][1] - fa[0][1]};
    if (std::abs(denom) > 1e-9 * la * lb) {  // crossing edges
      const double s = std::clamp((r[0] * db[1] - r[1] * db[0]) / denom, 0.0, 1.0);
      return {fa[0][0] + s * da[0], fa[0][1] + s * da[1]};
    }
    // Parallel edges: the middle of their common stretch, measured along a.
    const double t0 = (r[0] * da[0] + r[1] * da[1]) / (la * la);
    const double t1 = t0 + (db[0] * da[0] + db[1] * da[1]) / (la * la);
    const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
    if (lo <= hi) {
      const double t = 0.5 * (lo + hi);
      return {fa[0][0] + t * da[0], fa[0][1] + t * da[1]};
    }
  }
  // No common part (round-off at the rim): the mean of both features.
  Point2 mean{0.0, 0.0};
  for (const auto* f : {&fa, &fb})
    for (const Point2& p : *f) {
      mean[0] += 0.5 * p[0] / static_cast<double>(f->size());
      mean[1] += 0.5 * p[1] / static_cast<double>(f->size());
    }
  return mean;
}

Mat3 inverse(const Mat3& m) {
  Mat3 c;  // cofactors, transposed (the adjugate)
  c(0, 0) = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  c(0, 1) = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
  c(0, 2) = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  c(1, 0) = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
  c(1, 1) = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
  c(1, 2) = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
  c(2, 0) = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
  c(2, 1) = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
  c(2, 2) = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  const double det = m(0, 0) * c(0, 0) + m(0, 1) * c(1, 0) + m(0, 2) * c(2, 0);
  double size = 0.0;
  for (const double x : m.m) size = std::max(size, std::abs(x));
  if (!(std::abs(det) > 1e-14 * size * size * size))
    throw Error("inertia tensor is singular", "space_inverse_inertia",
                "a rigid polyhedron has a positive-definite inertia tensor");
  return c * (1.0 / det);
}

Mat3 transpose(const Mat3& m) {
  Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t(i, j) = m(j, i);
  return t;
}

Mat3 product(const Mat3& a, const Mat3& b) {
  Mat3 p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) p(i, j) += a(i, k) * b(k, j);
  return p;
}

/// How long the gap of two flying bodies along the fixed unit axis n (from a to b) is sure to
/// stay above `target`: +inf if never. For vertex i of a at offset r_i from the com, its height
/// along n is h_i(tau) = n.(c + v tau) + n.Rot(omega tau) r_i, with
///   h_i' <= n.v + |n x omega| r_perp_i   and   |h_i''| <= |omega|^2 r_perp_i,
/// r_perp_i the (constant) distance of the vertex from the spin axis through the com. Each
/// vertex pair (i of a, j of b) keeps h_j - h_i > target until the later of the first roots
/// of its linear and its quadratic (Taylor) lower bound; the step is the minimum over pairs.
/// The quadratic bound is what makes the step close to exact near contact, where the linear
/// one (conservative advancement proper) converges only geometrically for spinning bodies.
double guaranteed_gap_time(const PlacedBody& a, const FreeFlight& fa, const PlacedBody& b,
                           const FreeFlight& fb, const Vec3& n, double target) {
  struct VertexMotion {
    double height, rate, rate_bound, curvature_bound;
  };
  using Motions = ScratchArray<VertexMotion, 16>;
  auto motions = [&](const PlacedBody& body, const FreeFlight& f, double sign, Motions& out) {
    const double spin = norm(f.angular_velocity);
    const Vec3 axis = spin > 0.0 ? f.angular_velocity / spin : Vec3{};
    const double spin_across_n = norm(cross(n, f.angular_velocity));
    for (const Vec3& x : body.vertices) {
      const Vec3 r = x - body.centre;
      const double r_perp = norm(r - dot(r, axis) * axis);
      // sign = +1 for a (its heights count up towards b), -1 for b (counted down).
      out.push_back({sign * dot(n, x), sign * dot(n, f.velocity + cross(f.angular_velocity, r)),
                     sign * dot(n, f.velocity) + spin_across_n * r_perp, spin * spin * r_perp});
    }
  };
  Motions ma(a.vertices.size()), mb(b.vertices.size());
  motions(a, fa, 1.0, ma);
  motions(b, fb, -1.0, mb);
  double step = std::numeric_limits<double>::infinity();
  for (const VertexMotion& i : ma)
    for (const VertexMotion& j : mb) {
      const double slack = -j.height - i.height - target;  // h_j - h_i - target
      if (!(slack > 0.0)) return 0.0;
      const double closing_bound = i.rate_bound + j.rate_bound;
      const double linear =
          closing_bound > 0.0 ? slack / closing_bound : std::numeric_limits<double>::infinity();
      const double rate = -(i.rate + j.rate);  // d(h_j - h_i)/dt now
      const double curvature = 0.5 * (i.curvature_bound + j.curvature_bound);
      double quadratic = std::numeric_limits<double>::infinity();
      if (curvature > 0.0) {  // first positive root of slack + rate tau - curvature tau^2
        const double root = std::sqrt(rate * rate + 4.0 * curvature * slack);
        quadratic = rate <= 0.0 ? 2.0 * slack / (root - rate) : (rate + root) / (2.0 * curvature);
      } else if (rate < 0.0) {
        quadratic = slack / -rate;
      }
      step = std::min(step, std::max(linear, quadratic));
      if (step == 0.0) return 0.0;
    }
  return step;
}

/// Gaps above this fraction of the bodies' scale skip the axis test in placed_distance.
constexpr double kAxisTestBelow = 1e-6;

SeparationDistance placed_distance(const PlacedBody& placed_a, const PlacedBody& placed_b,
                                   double accuracy) {
  SeparationDistance d = gjk(placed_a, placed_b, accuracy);
  // GJK's lower bound is a separating plane's gap (the support of A - B along -v): well above
  // round-off it proves the bodies apart, and GJK on polytopes has then converged to the
  // distance, which no face or edge axis exceeds. The axis test matters only near contact,
  // where GJK's direction is round-off; skipping it elsewhere saves ~1/4 of a prediction.
  const double scale = placed_a.shape.circumradius() + placed_b.shape.circumradius() +
                       norm(placed_b.centre - placed_a.centre);
  if (!d.overlapping && d.lower > kAxisTestBelow * scale) return d;
  const AxisSeparation axis = axis_test(placed_a, placed_b);
  d.overlapping = axis.overlapping;  // the axis test is the exact overlap criterion
  if (d.overlapping) {
    d.lower = d.upper = 0.0;
    d.direction = axis.axis;
    return d;
  }
  if (axis.separation >= d.lower) {
    d.lower = axis.separation;
    d.direction = axis.axis;
  }
  d.upper = std::max(d.upper, d.lower);
  return d;
}

}  // namespace

BodyPose pose_at(const FreeFlight& flight, double t) {
  return {flight.position + flight.velocity * t,
          from_axis_angle(flight.angular_velocity, norm(flight.angular_velocity) * t) *
              flight.orientation};
}

FreeFlight nearest_image(const Box& box, const FreeFlight& a, FreeFlight b) {
  b.position = a.position + box.min_image(b.position - a.position);
  return b;
}

AxisSeparation overlap(const ConvexPolyhedron& a, const BodyPose& pose_a, const ConvexPolyhedron& b,
                       const BodyPose& pose_b) {
  return axis_test(PlacedBody(a, pose_a), PlacedBody(b, pose_b));
}

SeparationDistance distance(const ConvexPolyhedron& a, const BodyPose& pose_a,
                            const ConvexPolyhedron& b, const BodyPose& pose_b, double accuracy) {
  return placed_distance(PlacedBody(a, pose_a), PlacedBody(b, pose_b), accuracy);
}

double feature_distance(const ConvexPolyhedron& a, const BodyPose& pose_a,
                        const ConvexPolyhedron& b, const BodyPose& pose_b) {
  const PlacedBody placed_a(a, pose_a), placed_b(b, pose_b);
  if (axis_test(placed_a, placed_b).overlapping) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& x : placed_a.vertices)
    for (const PolyhedronFace& f : b.faces())
      best = std::min(best, point_face_distance(x, placed_b, f));
  for (const Vec3& x : placed_b.vertices)
    for (const PolyhedronFace& f : a.faces())
      best = std::min(best, point_face_distance(x, placed_a, f));
  for (const auto& [i, j] : a.edges())
    for (const auto& [k, l] : b.edges()) {
      const auto [p, q] = closest_points_of_segments(placed_a.vertices[i], placed_a.vertices[j],
                                                     placed_b.vertices[k], placed_b.vertices[l]);
      best = std::min(best, norm(q - p));
    }
  return best;
}

ContactGeometry contact_geometry(const ConvexPolyhedron& a, const BodyPose& pose_a,
                                 const ConvexPolyhedron& b, const BodyPose& pose_b,
                                 double feature_tolerance) {
  const PlacedBody placed_a(a, pose_a), placed_b(b, pose_b);
  const Vec3 n = axis_test(placed_a, placed_b).axis;
  // Plain references, not a structured binding: the lambda below captures them, which clang
  // 14 (the sanitizer and fuzz build) does not allow for bindings.
  const std::array<Vec3, 2> basis = plane_basis(n);
  const Vec3& u = basis[0];
  const Vec3& w = basis[1];
  const double top_a = placed_a.interval(n)[1], bottom_b = placed_b.interval(n)[0];
  // Each body's vertices within feature_tolerance of its support plane, projected on the plane.
  auto feature = [&](const PlacedBody& body, double plane, double sign) {
    std::vector<Point2> points;
    for (const Vec3& v : body.vertices)
      if (sign * (dot(v, n) - plane) >= -feature_tolerance)
        points.push_back({dot(v, u), dot(v, w)});
    std::vector<Point2> hull;
    for (const int k : convex_hull_2d(points, 1e-3 * feature_tolerance)) hull.push_back(points[k]);
    return hull;
  };
  const Point2 middle =
      feature_overlap_middle(feature(placed_a, top_a, 1.0), feature(placed_b, bottom_b, -1.0));
  return {0.5 * (top_a + bottom_b) * n + middle[0] * u + middle[1] * w, n};
}

PredictedContact predict_collision(const ConvexPolyhedron& a, const FreeFlight& flight_a,
                                   const ConvexPolyhedron& b, const FreeFlight& flight_b,
                                   double t_max, double tolerance, int max_iterations) {
  constexpr const char* kWhere = "predict_collision";
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw Error("tolerance must be positive, got " + std::to_string(tolerance), kWhere);
  if (!(t_max >= 0.0)) throw Error("t_max must be >= 0, got " + std::to_string(t_max), kWhere);
  PredictedContact none;
  none.checked_until = t_max;

  // Bounding spheres about the coms: no contact before they touch or after they part again.
  const double reach = a.circumradius() + b.circumradius();
  const Vec3 r0 = flight_b.position - flight_a.position;
  const Vec3 v_rel = flight_b.velocity - flight_a.velocity;
  const double qa = norm2(v_rel), qb = dot(r0, v_rel), qc = norm2(r0) - reach * reach;
  double t = 0.0, t_end = t_max;
  if (qa > 0.0) {
    const double disc = qb * qb - qa * qc;
    if (disc < 0.0) return none;  // spheres apart and never meeting
    const double root = std::sqrt(disc);
    t_end = std::min(t_max, (-qb + root) / qa);
    if (qc > 0.0) {
      if (qb >= 0.0) return none;  // apart and receding
      t = (-qb - root) / qa;
    }
  } else if (qc > 0.0) {
    return none;  // apart, not moving relative to each other
  }
  if (t > t_end) return none;

  const double spin_speed = norm(flight_a.angular_velocity) * a.circumradius() +
                            norm(flight_b.angular_velocity) * b.circumradius();
  const double speed_bound = norm(v_rel) + spin_speed;
  const double feature_tolerance = 2.0 * tolerance + 1e-9 * reach;
  PredictedContact result;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    result.iterations = iteration;
    const BodyPose pose_a = pose_at(flight_a, t), pose_b = pose_at(flight_b, t);
    const PlacedBody placed_a(a, pose_a), placed_b(b, pose_b);
    const SeparationDistance d = placed_distance(placed_a, placed_b, 0.25 * tolerance);
    double gap = d.lower;
    bool gap_along_axis = true;  // gap was measured along d.direction (else: exact distance)
    if (d.overlapping || d.upper <= tolerance || gap <= 0.5 * tolerance) {
      if (d.overlapping) {
        const double depth = -axis_test(placed_a, placed_b).separation;
        if (depth > tolerance)
          throw Error("bodies overlap by " + std::to_string(depth) + " at t = " + std::to_string(t),
                      kWhere,
                      t == 0.0 ? "start from non-overlapping bodies"
                               : "a contact was stepped over: please report this");
      }
      if (!d.overlapping && d.upper > tolerance) {
        // A loose lower bound (closest features vertex-edge or vertex-vertex): the exact one.
        gap = feature_distance(a, pose_a, b, pose_b);
        gap_along_axis = false;
      }
      if (d.overlapping || gap <= tolerance) {
        const ContactGeometry contact = contact_geometry(a, pose_a, b, pose_b, feature_tolerance);
        const Vec3 u_a =
            flight_a.velocity + cross(flight_a.angular_velocity, contact.point - pose_a.position);
        const Vec3 u_b =
            flight_b.velocity + cross(flight_b.angular_velocity, contact.point - pose_b.position);
        if (dot(u_b - u_a, contact.normal) < 0.0) {
          result.found = true;
          result.time = t;
          result.contact = contact;
          result.gap = d.upper;
          result.checked_until = t;
          return result;
        }
        // Touching but separating (just after a collision): step over. The gap can shrink by
        // at most `tolerance` in this step.
        if (!(speed_bound > 0.0)) return none;
        t += std::max(gap, tolerance) / speed_bound;
        if (t > t_end) return none;
        continue;
      }
    }
    // Without an axis the plain bound |v_rel| + |omega_a| R_a + |omega_b| R_b; with one, the
    // per-vertex bounds along it (which reduce to max(0, -v_rel.n) + spin terms at worst).
    double step = (gap - 0.5 * tolerance) / speed_bound;
    if (gap_along_axis)
      step = std::max(step, guaranteed_gap_time(placed_a, flight_a, placed_b, flight_b, d.direction,
                                                0.5 * tolerance));
    if (step == std::numeric_limits<double>::infinity()) return none;  // the gap never closes
    if (!(step > 0.0)) break;  // cannot advance: report how far the search got
    t += step;
    if (t > t_end) return none;
  }
  result.checked_until = t;
  return result;
}

Mat3 space_inverse_inertia(const Mat3& body_inertia, const Quat& orientation) {
  const Mat3 r = to_rotation_matrix(orientation);
  return product(product(r, inverse(body_inertia)), transpose(r));
}

double resolve_collision(CollidingBody& a, CollidingBody& b, const ContactGeometry& contact,
                         double restitution) {
  const Vec3& n = contact.normal;
  const Vec3 r_a = contact.point - a.position, r_b = contact.point - b.position;
  const Vec3 u_rel =
      (b.velocity + cross(b.angular_velocity, r_b)) - (a.velocity + cross(a.angular_velocity, r_a));
  const double approach = dot(u_rel, n);
  if (approach >= 0.0) return 0.0;
  const Vec3 turn_a = mat_vec(a.inverse_inertia, cross(r_a, n));
  const Vec3 turn_b = mat_vec(b.inverse_inertia, cross(r_b, n));
  const double inverse_effective_mass =
      1.0 / a.mass + 1.0 / b.mass + dot(n, cross(turn_a, r_a) + cross(turn_b, r_b));
  const double j = -(1.0 + restitution) * approach / inverse_effective_mass;
  a.velocity -= (j / a.mass) * n;
  b.velocity += (j / b.mass) * n;
  a.angular_velocity -= j * turn_a;
  b.angular_velocity += j * turn_b;
  return j;
}

}  // namespace mesopart
