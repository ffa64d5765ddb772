#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "mesopart/bodies/shape.hpp"
#include "mesopart/core/error.hpp"

using namespace mesopart;

namespace {
constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

/// Lens (intersection) volume of two spheres of radii r1, r2 at centre distance d.
double lens_volume(double r1, double r2, double d) {
  const double t = r1 + r2 - d;
  return kPi * t * t * (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) /
         (12 * d);
}
}  // namespace

TEST(CubeOfSpheres, ExcludedVolumeFactorMatchesPaperFormula) {
  // A_c = [2(N-1)]^3 + 4 pi/3 (3N^2 - 3N + 1), written out by hand for N = 2..5.
  const double expected[] = {8 + 28 * kPi / 3, 64 + 76 * kPi / 3, 216 + 148 * kPi / 3,
                             512 + 244 * kPi / 3};
  for (int n = 2; n <= 5; ++n) {
    EXPECT_NEAR(cube_excluded_volume_factor(n), expected[n - 2], 1e-12) << "N = " << n;
    const double ratio = std::cbrt(4 * kPi / 3 / expected[n - 2]);
    EXPECT_NEAR(cube_sphere_radius_over_equal_volume_sphere(n), ratio, 1e-12) << "N = " << n;
    // The built cube's sphere radius is r_c = (edge^3 / A_c)^(1/3).
    const Shape cube = cube_of_spheres(n, 2.5, 1.0);
    EXPECT_NEAR(cube.spheres[0].radius, 2.5 / std::cbrt(expected[n - 2]), 1e-12);
  }
  EXPECT_NEAR(cube_excluded_volume_factor(1), 4 * kPi / 3, 1e-12);  // one sphere of volume V
  // Paper eq. (3): r_c = 0.483 r_sphere for N = 2 (the formula gives 0.48237).
  EXPECT_NEAR(cube_sphere_radius_over_equal_volume_sphere(2), 0.483, 1e-3);
  EXPECT_NEAR(cube_sphere_radius_over_equal_volume_sphere(2), 0.48237, 1e-5);
}

TEST(CubeOfSpheres, ParentCubeMassAndInertiaForEveryN) {
  const double edge = 1.7, mass = 3.2;
  for (int n = 1; n <= 8; ++n) {
    const Shape cube = cube_of_spheres(n, edge, mass);
    ASSERT_EQ(cube.spheres.size(), static_cast<std::size_t>(n * n * n));
    EXPECT_DOUBLE_EQ(cube.mass, mass);
    EXPECT_DOUBLE_EQ(cube.volume, edge * edge * edge);
    EXPECT_DOUBLE_EQ(cube.reference_length, edge);
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(cube.principal_moments[d], mass * edge * edge / 6, 1e-14);
    Vec3 centre;
    const double r = cube.spheres[0].radius;
    const double spacing = 2 * r;  // neighbours touch on the paper's lattice
    for (const auto& s : cube.spheres) {
      EXPECT_EQ(s.radius, r);
      centre += s.offset;
      for (int d = 0; d < 3; ++d) {  // on the lattice (i - (n-1)/2) * spacing
        const double index = s.offset[d] / spacing + 0.5 * (n - 1);
        EXPECT_NEAR(index, std::round(index), 1e-9);
        EXPECT_GE(std::round(index), 0);
        EXPECT_LE(std::round(index), n - 1);
      }
    }
    EXPECT_NEAR(norm(centre / static_cast<double>(n * n * n)), 0.0, 1e-12);
    if (n > 1) {
      EXPECT_NEAR(norm(cube.spheres[1].offset - cube.spheres[0].offset), spacing, 1e-12);
    }
  }
  EXPECT_THROW(cube_of_spheres(0, 1.0, 1.0), Error);
}

TEST(CubeOfSpheres, ExactUnionVolumeEqualsEdgeCubed) {
  const double edge = 2.0;
  for (int n = 1; n <= 3; ++n) {
    const Shape cube = cube_of_spheres(n, edge, 1.0, CubeVolumeRule::exact_union);
    ASSERT_EQ(cube.spheres.size(), static_cast<std::size_t>(n * n * n));
    EXPECT_NEAR(union_volume(cube.spheres) / (edge * edge * edge), 1.0, 1e-4) << "N = " << n;
    // The check at a finer grid guards against fitting the grid's own error.
    EXPECT_NEAR(union_volume(cube.spheres, 800) / (edge * edge * edge), 1.0, 1e-4) << "N = " << n;
    if (n > 1) {
      EXPECT_NEAR(norm(cube.spheres[1].offset - cube.spheres[0].offset), edge / n, 1e-12);
    }
    EXPECT_DOUBLE_EQ(cube.principal_moments.x, edge * edge / 6);
  }
  // N = 1: one sphere of volume edge^3.
  EXPECT_NEAR(cube_of_spheres(1, edge, 1.0, CubeVolumeRule::exact_union).spheres[0].radius,
              std::cbrt(3 / (4 * kPi)) * edge, 1e-4 * edge);
}

TEST(UnionVolume, OneSphereAndLens) {
  const double r = 0.8;
  EXPECT_NEAR(union_volume({{{0.3, -1, 2}, r}}) / sphere_volume(r), 1.0, 1e-4);
  const double r1 = 1.0, r2 = 0.6, d = 1.1;
  const double exact = sphere_volume(r1) + sphere_volume(r2) - lens_volume(r1, r2, d);
  const double got = union_volume({{{0, 0, 0}, r1}, {Vec3{1, 2, 2} * (d / 3), r2}});
  EXPECT_NEAR(got / exact, 1.0, 1e-4);
  // Second moments of one sphere: I = 2/5 V r^2 about its centre, plus the parallel-axis term.
  const UnionIntegrals one = union_integrals({{{0.3, 0, 0}, r}});
  EXPECT_NEAR(one.first_moment.x / one.volume, 0.3, 1e-6);
  EXPECT_NEAR(one.inertia_about_origin(0, 0) / (0.4 * one.volume * r * r), 1.0, 1e-4);
  EXPECT_NEAR(one.inertia_about_origin(1, 1) / (one.volume * (0.4 * r * r + 0.09)), 1.0, 1e-4);
}

TEST(ShapeFromSpheres, DumbbellCentreOfMassAndPrincipalMoments) {
  // Two touching unit spheres (touching counts as connected) along a tilted axis.
  const double r = 1.0, density = 2.0;
  const Vec3 c0{0.5, -1.0, 3.0};
  const Vec3 u = Vec3{1, 2, 2} / 3.0;
  const Shape s = shape_from_spheres({{c0 + u * r, r}, {c0 - u * r, r}}, {}, {}, density);
  const double m_sphere = density * sphere_volume(r);
  EXPECT_NEAR(s.mass / (2 * m_sphere), 1.0, 1e-4);
  EXPECT_NEAR(norm(s.input_frame_com - c0), 0.0, 1e-6);
  std::array<double, 3> m{s.principal_moments.x, s.principal_moments.y, s.principal_moments.z};
  std::sort(m.begin(), m.end());
  EXPECT_NEAR(m[0] / (0.8 * m_sphere * r * r), 1.0, 1e-4);  // about the axis
  EXPECT_NEAR(m[1] / (2.8 * m_sphere * r * r), 1.0, 1e-4);  // 2 (2/5 m r^2 + m r^2)
  EXPECT_NEAR(m[2] / (2.8 * m_sphere * r * r), 1.0, 1e-4);
  // Body frame: the spheres sit at +-r on the principal axis of the smallest moment.
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (s.principal_moments[d] < s.principal_moments[axis]) axis = d;
  for (const auto& sp : s.spheres) {
    EXPECT_NEAR(std::abs(sp.offset[axis]), r, 1e-6);
    EXPECT_NEAR(norm(sp.offset), r, 1e-6);
  }
  EXPECT_NEAR(norm(s.spheres[0].offset + s.spheres[1].offset), 0.0, 1e-9);
  // input = com + R body, with R a proper rotation (det +1).
  const Mat3& rot = s.input_frame_axes;
  const double det = rot(0, 0) * (rot(1, 1) * rot(2, 2) - rot(1, 2) * rot(2, 1)) -
                     rot(0, 1) * (rot(1, 0) * rot(2, 2) - rot(1, 2) * rot(2, 0)) +
                     rot(0, 2) * (rot(1, 0) * rot(2, 1) - rot(1, 1) * rot(2, 0));
  EXPECT_NEAR(det, 1.0, 1e-12);
  const Vec3 body = s.spheres[0].offset;
  Vec3 back = s.input_frame_com;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) back[i] += rot(i, j) * body[j];
  EXPECT_NEAR(norm(back - (c0 + u * r)), 0.0, 1e-6);
}

TEST(ShapeFromSpheres, GivenMassAndInertiaOverride) {
  const Mat3 inertia{{3, 0, 0, 0, 2, 0, 0, 0, 1}};
  const Shape s = shape_from_spheres({{{0, 0, 0}, 1.0}}, 5.0, inertia);
  EXPECT_DOUBLE_EQ(s.mass, 5.0);
  EXPECT_NEAR(s.principal_moments.x, 3, 1e-12);
  EXPECT_NEAR(s.principal_moments.z, 1, 1e-12);
  // Given mass alone rescales the density: I = 2/5 m r^2.
  const Shape t = shape_from_spheres({{{1, 1, 1}, 0.5}}, 5.0);
  EXPECT_NEAR(t.principal_moments.y / (0.4 * 5.0 * 0.25), 1.0, 1e-4);
  // Point sites are fine when mass and inertia are both given.
  EXPECT_NO_THROW(shape_from_spheres({{{0, 0, 0}, 0.0}, {{5, 0, 0}, 0.0}}, 1.0, inertia));
}

TEST(ShapeFromSpheres, BadInputThrows) {
  EXPECT_THROW(shape_from_spheres({}), Error);
  EXPECT_THROW(shape_from_spheres({{{0, 0, 0}, -1.0}}), Error);
  EXPECT_THROW(shape_from_spheres({{{0, 0, 0}, 0.0}}), Error);                // zero volume
  EXPECT_THROW(shape_from_spheres({{{0, 0, 0}, 0.0}}, 1.0), Error);           // inertia missing
  EXPECT_NO_THROW(shape_from_spheres({{{0, 0, 0}, 1.0}, {{0, 0, 2}, 1.0}}));  // touching
  try {
    shape_from_spheres({{{0, 0, 0}, 1.0}, {{0, 0, 1.5}, 1.0}, {{0, 0, 4.1}, 1.0}});
    FAIL() << "disconnected shape accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 pieces"), std::string::npos) << what;
    EXPECT_NE(what.find("spheres {0,1}"), std::string::npos) << what;
    EXPECT_NE(what.find("spheres {2}"), std::string::npos) << what;
  }
}

TEST(RodOfSpheres, AxisAlongZAndUnionVolume) {
  const int n = 5;
  const double diameter = 1.0, overlap = 0.3, mass = 2.0;
  const Shape rod = rod_of_spheres(n, diameter, overlap, mass);
  ASSERT_EQ(rod.spheres.size(), 5u);
  EXPECT_NEAR(rod.reference_length, 3.8, 1e-12);
  EXPECT_NEAR(rod_aspect_ratio(n, overlap), 3.8, 1e-12);
  EXPECT_DOUBLE_EQ(rod.mass, mass);
  for (int k = 0; k < n; ++k) {  // kept along z, centred, spaced D (1 - overlap)
    EXPECT_NEAR(rod.spheres[k].offset.x, 0, 1e-9);
    EXPECT_NEAR(rod.spheres[k].offset.y, 0, 1e-9);
    EXPECT_NEAR(rod.spheres[k].offset.z, (k - 2) * 0.7, 1e-6);
  }
  EXPECT_LT(rod.principal_moments.z, rod.principal_moments.x);
  EXPECT_NEAR(rod.principal_moments.x, rod.principal_moments.y, 1e-6 * rod.principal_moments.x);
  const double r = 0.5 * diameter;
  const double exact = n * sphere_volume(r) - (n - 1) * lens_volume(r, r, 0.7 * diameter);
  EXPECT_NEAR(rod.volume / exact, 1.0, 1e-4);
  EXPECT_THROW(rod_of_spheres(0, 1.0, 0.0, 1.0), Error);
  EXPECT_THROW(rod_of_spheres(3, 1.0, 1.0, 1.0), Error);
}

TEST(SingleSphere, MassAndInertia) {
  const Shape s = single_sphere(0.5, 3.0);
  EXPECT_DOUBLE_EQ(s.volume, sphere_volume(0.5));
  EXPECT_DOUBLE_EQ(s.principal_moments.y, 0.4 * 3.0 * 0.25);
  EXPECT_THROW(single_sphere(0.0, 1.0), Error);
}

TEST(SymmetricEigen, ReconstructsMatrix) {
  const Mat3 a{{4, 1, -2, 1, 3, 0.5, -2, 0.5, 1}};
  Mat3 v;
  const Vec3 w = symmetric_eigen(a, v);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0, orth = 0;
      for (int k = 0; k < 3; ++k) {
        sum += v(i, k) * w[k] * v(j, k);
        orth += v(k, i) * v(k, j);
      }
      EXPECT_NEAR(sum, a(i, j), 1e-12);
      EXPECT_NEAR(orth, i == j ? 1.0 : 0.0, 1e-12);
    }
  EXPECT_NEAR(w.x + w.y + w.z, a.trace(), 1e-12);
}
