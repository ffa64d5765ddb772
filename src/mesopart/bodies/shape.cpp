#include "mesopart/bodies/shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "mesopart/core/error.hpp"

namespace mesopart {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kWhere = "bodies/shape";

Mat3 identity() {
  return Mat3{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
}

Mat3 diagonal(const Vec3& d) {
  return Mat3{{d.x, 0, 0, 0, d.y, 0, 0, 0, d.z}};
}

/// Inertia tensor of a point mass m at r about the origin: m (r.r 1 - r r^T).
Mat3 point_inertia(double m, const Vec3& r) {
  Mat3 t = diagonal({norm2(r), norm2(r), norm2(r)});
  t.add_outer(-r, r);
  return t * m;
}

double det(const Mat3& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

/// Labels of the connected pieces of the contact graph (touching spheres are connected).
std::vector<int> connected_pieces(const std::vector<ShapeSphere>& spheres, int& n_pieces) {
  const int n = static_cast<int>(spheres.size());
  std::vector<int> piece(n, -1);
  n_pieces = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (piece[seed] >= 0) continue;
    std::vector<int> stack{seed};
    piece[seed] = n_pieces;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int j = 0; j < n; ++j) {
        if (piece[j] >= 0) continue;
        const double reach = (spheres[i].radius + spheres[j].radius) * (1.0 + 1e-9);
        if (norm(spheres[i].offset - spheres[j].offset) <= reach) {
          piece[j] = n_pieces;
          stack.push_back(j);
        }
      }
    }
    ++n_pieces;
  }
  return piece;
}

/// Describes the pieces of a disconnected body for the error message: "{0,1} {2}".
std::string describe_pieces(const std::vector<int>& piece, int n_pieces) {
  std::string out;
  for (int p = 0; p < n_pieces; ++p) {
    std::vector<int> members;
    for (int i = 0; i < static_cast<int>(piece.size()); ++i)
      if (piece[i] == p) members.push_back(i);
    out += fmt::format("{}piece {}: spheres {{{}}}", p ? "; " : "", p, fmt::join(members, ","));
  }
  return out;
}

}  // namespace

Vec3 symmetric_eigen(const Mat3& input, Mat3& vectors) {
  Mat3 a = input;
  vectors = identity();
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    const double scale = a(0, 0) * a(0, 0) + a(1, 1) * a(1, 1) + a(2, 2) * a(2, 2);
    if (off <= 1e-30 * scale || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a(p, q) == 0.0) continue;
        // Rotation angle that zeroes a(p,q) (Numerical Recipes' stable form).
        const double theta = (a(q, q) - a(p, p)) / (2.0 * a(p, q));
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1.0 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // a <- a J
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // a <- J^T a
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {  // V <- V J
          const double vkp = vectors(k, p), vkq = vectors(k, q);
          vectors(k, p) = c * vkp - s * vkq;
          vectors(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  // A product of Jacobi rotations is already a proper rotation (det +1).
  return {a(0, 0), a(1, 1), a(2, 2)};
}

UnionIntegrals union_integrals(const std::vector<ShapeSphere>& spheres, int resolution) {
  if (resolution < 2) throw Error(fmt::format("resolution {} < 2", resolution), kWhere);
  UnionIntegrals out;
  if (spheres.empty()) return out;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& s : spheres) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.offset[d] - s.radius);
      hi[d] = std::max(hi[d], s.offset[d] + s.radius);
    }
  }
  const double hx = (hi.x - lo.x) / resolution, hy = (hi.y - lo.y) / resolution;
  if (!(hx > 0 && hy > 0)) return out;
  const double cell_area = hx * hy;
  // Sums over columns of L, z1 = int z dz, z2 = int z^2 dz, weighted by x, y, x^2 ...
  double s1 = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  struct RowSphere {
    double y, z, r2;
  };
  std::vector<RowSphere> row;
  std::vector<std::pair<double, double>> chords;
  for (int ix = 0; ix < resolution; ++ix) {
    const double x = lo.x + (ix + 0.5) * hx;
    row.clear();
    for (const auto& s : spheres) {
      const double r2 = s.radius * s.radius - (x - s.offset.x) * (x - s.offset.x);
      if (r2 > 0) row.push_back({s.offset.y, s.offset.z, r2});
    }
    if (row.empty()) continue;
    // Row sums, multiplied by x afterwards (keeps the inner loop short).
    double r1 = 0, ry = 0, rz = 0, ryy = 0, rzz = 0, ryz = 0;
    for (int iy = 0; iy < resolution; ++iy) {
      const double y = lo.y + (iy + 0.5) * hy;
      chords.clear();
      for (const auto& rs : row) {
        const double h2 = rs.r2 - (y - rs.y) * (y - rs.y);
        if (h2 > 0) {
          const double h = std::sqrt(h2);
          chords.emplace_back(rs.z - h, rs.z + h);
        }
      }
      if (chords.empty()) continue;
      std::sort(chords.begin(), chords.end());
      double length = 0, z1 = 0, z2 = 0;
      double a = chords[0].first, b = chords[0].second;
      auto close = [&](double za, double zb) {
        length += zb - za;
        z1 += 0.5 * (zb * zb - za * za);
        z2 += (zb * zb * zb - za * za * za) / 3.0;
      };
      for (std::size_t k = 1; k < chords.size(); ++k) {
        if (chords[k].first > b) {
          close(a, b);
          a = chords[k].first;
          b = chords[k].second;
        } else {
          b = std::max(b, chords[k].second);
        }
      }
      close(a, b);
      r1 += length;
      ry += y * length;
      rz += z1;
      ryy += (y * y + hy * hy / 12.0) * length;  // exact y^2 average over the cell width
      rzz += z2;
      ryz += y * z1;
    }
    s1 += r1;
    sx += x * r1;
    sy += ry;
    sz += rz;
    sxx += (x * x + hx * hx / 12.0) * r1;
    syy += ryy;
    szz += rzz;
    sxy += x * ry;
    sxz += x * rz;
    syz += ryz;
  }
  out.volume = s1 * cell_area;
  out.first_moment = Vec3{sx, sy, sz} * cell_area;
  Mat3& t = out.inertia_about_origin;
  t(0, 0) = (syy + szz) * cell_area;
  t(1, 1) = (sxx + szz) * cell_area;
  t(2, 2) = (sxx + syy) * cell_area;
  t(0, 1) = t(1, 0) = -sxy * cell_area;
  t(0, 2) = t(2, 0) = -sxz * cell_area;
  t(1, 2) = t(2, 1) = -syz * cell_area;
  return out;
}

double union_volume(const std::vector<ShapeSphere>& spheres, int resolution) {
  return union_integrals(spheres, resolution).volume;
}

double cube_excluded_volume_factor(int n) {
  if (n < 1) throw Error(fmt::format("cube subdivision N = {} < 1", n), kWhere, "use N >= 1");
  const double nd = n;
  return std::pow(2.0 * (nd - 1.0), 3) + 4.0 * kPi / 3.0 * (3.0 * nd * nd - 3.0 * nd + 1.0);
}

double cube_sphere_radius_over_equal_volume_sphere(int n) {
  return std::cbrt(4.0 * kPi / 3.0 / cube_excluded_volume_factor(n));
}

Shape cube_of_spheres(int n, double edge, double mass, CubeVolumeRule rule) {
  if (n < 1) throw Error(fmt::format("cube subdivision N = {} < 1", n), kWhere, "use N >= 1");
  if (!(edge > 0) || !(mass > 0))
    throw Error(fmt::format("cube edge {} and mass {} must be positive", edge, mass), kWhere);
  double radius = 0, spacing = 0;
  auto lattice = [n](double a, double r) {
    std::vector<ShapeSphere> spheres;
    spheres.reserve(static_cast<std::size_t>(n) * n * n);
    const double c = 0.5 * (n - 1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) spheres.push_back({Vec3{i - c, j - c, k - c} * a, r});
    return spheres;
  };
  if (rule == CubeVolumeRule::excluded_volume) {
    radius = std::cbrt(edge * edge * edge / cube_excluded_volume_factor(n));
    spacing = 2.0 * radius;
  } else {
    spacing = edge / n;
    // Union volume grows monotonically with r: from below edge^3 at r = spacing/2 (touching,
    // pi/6 of it) to above at the radius of a sphere of volume edge^3 around any one centre.
    double r_lo = 0.5 * spacing, r_hi = std::cbrt(3.0 / (4.0 * kPi)) * edge * 1.0001;
    const double target = edge * edge * edge;
    for (int it = 0; it < 30; ++it) {
      const double r_mid = 0.5 * (r_lo + r_hi);
      (union_volume(lattice(spacing, r_mid)) < target ? r_lo : r_hi) = r_mid;
    }
    radius = 0.5 * (r_lo + r_hi);
  }
  Shape shape;
  shape.name = fmt::format("cube_n{}", n);
  shape.spheres = lattice(spacing, radius);
  shape.volume = edge * edge * edge;
  shape.mass = mass;
  const double moment = mass * edge * edge / 6.0;
  shape.principal_moments = {moment, moment, moment};
  shape.reference_length = edge;
  return shape;
}

double rod_aspect_ratio(int n_spheres, double overlap_fraction) {
  return (n_spheres - 1) * (1.0 - overlap_fraction) + 1.0;
}

Shape rod_of_spheres(int n_spheres, double diameter, double overlap_fraction, double mass) {
  if (n_spheres < 1) throw Error(fmt::format("rod of {} spheres", n_spheres), kWhere, "use >= 1");
  if (!(overlap_fraction >= 0 && overlap_fraction < 1))
    throw Error(fmt::format("rod overlap fraction {} outside [0, 1)", overlap_fraction), kWhere);
  if (!(diameter > 0)) throw Error(fmt::format("rod diameter {} <= 0", diameter), kWhere);
  const double spacing = diameter * (1.0 - overlap_fraction);
  std::vector<ShapeSphere> spheres;
  for (int i = 0; i < n_spheres; ++i)
    spheres.push_back({Vec3{0, 0, (i - 0.5 * (n_spheres - 1)) * spacing}, 0.5 * diameter});
  Shape shape = shape_from_spheres(std::move(spheres), mass);
  shape.name = fmt::format("rod_n{}", n_spheres);
  shape.reference_length = diameter * rod_aspect_ratio(n_spheres, overlap_fraction);
  return shape;
}

Shape single_sphere(double radius, double mass) {
  if (!(radius > 0) || !(mass > 0))
    throw Error(fmt::format("sphere radius {} and mass {} must be positive", radius, mass), kWhere);
  Shape shape;
  shape.name = "sphere";
  shape.spheres = {{Vec3{}, radius}};
  shape.volume = 4.0 / 3.0 * kPi * radius * radius * radius;
  shape.mass = mass;
  const double moment = 0.4 * mass * radius * radius;
  shape.principal_moments = {moment, moment, moment};
  shape.reference_length = 2.0 * radius;
  return shape;
}

Shape shape_from_spheres(std::vector<ShapeSphere> spheres, std::optional<double> mass,
                         std::optional<Mat3> inertia, double density, int resolution) {
  if (spheres.empty()) throw Error("shape has no spheres", kWhere, "give at least one sphere");
  const bool point_sites_allowed = mass.has_value() && inertia.has_value();
  bool any_positive = false;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const double r = spheres[i].radius;
    const Vec3& c = spheres[i].offset;
    if (!std::isfinite(r) || r < 0 || !std::isfinite(c.x + c.y + c.z))
      throw Error(fmt::format("sphere {} has radius {} or a non-finite centre", i, r), kWhere);
    if (r == 0 && !point_sites_allowed)
      throw Error(fmt::format("sphere {} has zero radius (no volume)", i), kWhere,
                  "give both mass and inertia for shapes with zero-volume sites");
    any_positive = any_positive || r > 0;
  }
  if (mass && !(*mass > 0)) throw Error(fmt::format("shape mass {} <= 0", *mass), kWhere);
  if (!(density > 0)) throw Error(fmt::format("shape density {} <= 0", density), kWhere);
  if (any_positive) {
    int n_pieces = 0;
    const auto piece = connected_pieces(spheres, n_pieces);
    if (n_pieces > 1)
      throw Error(fmt::format("shape is not one connected body: {} pieces ({})", n_pieces,
                              describe_pieces(piece, n_pieces)),
                  kWhere, "spheres i and j are connected when |c_i - c_j| <= r_i + r_j");
  }

  const UnionIntegrals integrals =
      any_positive ? union_integrals(spheres, resolution) : UnionIntegrals{};
  Vec3 com;
  if (integrals.volume > 0) {
    com = integrals.first_moment / integrals.volume;
  } else {
    for (const auto& s : spheres) com += s.offset;
    com /= static_cast<double>(spheres.size());
  }
  const double body_density = mass && integrals.volume > 0 ? *mass / integrals.volume : density;
  const double body_mass = mass ? *mass : density * integrals.volume;
  Mat3 tensor;
  if (inertia) {
    tensor = *inertia;
  } else {  // parallel-axis shift to the centre of mass: I_com = I_0 - M (c.c 1 - c c^T)
    tensor =
        (integrals.inertia_about_origin + point_inertia(-integrals.volume, com)) * body_density;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      tensor(i, j) = tensor(j, i) = 0.5 * (tensor(i, j) + tensor(j, i));

  Mat3 vectors;
  const Vec3 values = symmetric_eigen(tensor, vectors);
  // Pair each eigenvector with the input axis it lies closest to (greedy on |component|), so a
  // shape already in its principal frame keeps its axes; then make the frame proper.
  std::array<int, 3> column_for_axis{-1, -1, -1};
  std::array<bool, 3> used{false, false, false};
  for (int pass = 0; pass < 3; ++pass) {
    double best = -1;
    int best_axis = 0, best_col = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (column_for_axis[axis] >= 0) continue;
      for (int col = 0; col < 3; ++col)
        if (!used[col] && std::abs(vectors(axis, col)) > best) {
          best = std::abs(vectors(axis, col));
          best_axis = axis;
          best_col = col;
        }
    }
    column_for_axis[best_axis] = best_col;
    used[best_col] = true;
  }
  Mat3 rotation;  // columns: principal axes in the input frame
  Vec3 moments;
  for (int axis = 0; axis < 3; ++axis) {
    const int col = column_for_axis[axis];
    const double sign = vectors(axis, col) < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) rotation(k, axis) = sign * vectors(k, col);
    moments[axis] = values[col];
  }
  if (det(rotation) < 0)
    for (int k = 0; k < 3; ++k) rotation(k, 2) = -rotation(k, 2);

  Shape shape;
  shape.name = "spheres";
  for (auto& s : spheres) {
    const Vec3 d = s.offset - com;
    Vec3 body;  // R^T d
    for (int a = 0; a < 3; ++a)
      body[a] = rotation(0, a) * d.x + rotation(1, a) * d.y + rotation(2, a) * d.z;
    s.offset = body;
  }
  shape.spheres = std::move(spheres);
  shape.volume = integrals.volume;
  shape.mass = body_mass;
  shape.principal_moments = moments;
  shape.input_frame_com = com;
  shape.input_frame_axes = rotation;
  double extent = 0;
  for (const auto& s : shape.spheres) extent = std::max(extent, norm(s.offset) + s.radius);
  shape.reference_length = 2.0 * extent;
  return shape;
}

}  // namespace mesopart
