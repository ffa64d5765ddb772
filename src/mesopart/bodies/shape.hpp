// Shape: a rigid body made of fused spheres ("blackberry" model, seed paper section 2.3), in its
// body frame (centre of mass at the origin, principal axes along x, y, z). Builders for cubes,
// rods, single spheres and arbitrary sphere lists, plus the union-volume integrals they use.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "mesopart/core/mat3.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

/// One constituent sphere: centre in the body frame and radius.
struct ShapeSphere {
  Vec3 offset;
  double radius = 0.0;
};

/// A rigid body of fused spheres. After any builder the body frame is the principal frame:
/// `axes` is the identity and `principal_moments` are the diagonal of the inertia tensor.
struct Shape {
  std::string name;
  std::vector<ShapeSphere> spheres;
  double volume = 0.0;  // of the body the shape stands for (parent cube, or the union)
  double mass = 0.0;
  Vec3 principal_moments;
  Mat3 axes{{1, 0, 0, 0, 1, 0, 0, 0, 1}};  // body frame = principal axes: identity after build
  double reference_length = 0.0;           // cube edge, rod length L, sphere diameter; for
                                  // shape_from_spheres the bounding-sphere diameter about the com
  /// Where the input coordinates of shape_from_spheres came from: input = com + R * body,
  /// with R's columns the principal axes written in the input frame (identity for builders
  /// that already build in the principal frame).
  Vec3 input_frame_com;
  Mat3 input_frame_axes{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
};

/// How the sphere radius of a subdivided cube is chosen.
///  excluded_volume (the seed paper, eqs. 1-3): the N^3 spheres of radius r_c sit on a cubic
///    lattice of spacing 2 r_c (neighbours touch), centred on the body, and r_c is fixed by
///    V_cuboid = A_c r_c^3 with A_c = [2(N-1)]^3 + (4 pi/3)(3N^2 - 3N + 1) and V_cuboid = edge^3
///    (the paper: "each of the lattice points is populated with a sphere whose radius is a
///    function of the desired total excluded volume of parent cuboid particle"). A_c r_c^3 is
///    the cube spanned by the centres, [2(N-1) r_c]^3, plus N^3-(N-1)^3 = 3N^2-3N+1 whole
///    spheres; at N = 1 it is the single sphere. The paper then sets this volume equal to a
///    sphere's, 4/3 pi r_sphere^3, giving r_c/r_sphere = (4 pi / (3 A_c))^(1/3), quoted as
///    "r_cube = 0.483 r_sphere for N = 2". The formula gives 0.48237 (which rounds to 0.482;
///    the paper's last digit is off by one, no other reading of eqs. 1-3 we tried gives
///    0.483 exactly); we implement the formula as written.
///  exact_union: spheres at the centres of the N^3 sub-cubes (spacing edge/N) and the radius
///    found by bisection so that the numerically integrated volume of their union (see
///    union_volume) equals edge^3.
enum class CubeVolumeRule { excluded_volume, exact_union };

/// A_c of the seed paper, eq. (2): V_cuboid = A_c r_c^3 for N spheres per edge.
double cube_excluded_volume_factor(int n);
/// r_c / r_sphere of eq. (3): the component sphere radius over the radius of the sphere whose
/// volume equals V_cuboid. 0.48237 for N = 2.
double cube_sphere_radius_over_equal_volume_sphere(int n);

/// Cube of edge `edge` subdivided into n^3 spheres (n >= 1). Mass, volume (edge^3) and inertia
/// (m edge^2 / 6 about every axis) are those of the parent solid cube for every n.
Shape cube_of_spheres(int n, double edge, double mass,
                      CubeVolumeRule rule = CubeVolumeRule::excluded_volume);

/// Rod: n_spheres spheres of the given diameter along z, centres spaced
/// diameter * (1 - overlap_fraction), 0 <= overlap_fraction < 1 (0 = touching).
/// Volume and inertia are those of the overlapping union (integrated numerically, uniform
/// density mass / union volume); reference_length is the rod length L.
Shape rod_of_spheres(int n_spheres, double diameter, double overlap_fraction, double mass);
/// L / D of such a rod: ((n - 1)(1 - overlap) + 1).
double rod_aspect_ratio(int n_spheres, double overlap_fraction);

/// One sphere: I = 2/5 m r^2.
Shape single_sphere(double radius, double mass);

/// Any shape from sphere centres and radii (any frame). Volume, centre of mass and inertia of
/// the overlapping union are integrated numerically (deterministic grid, see union_volume) at
/// uniform `density`; a given mass rescales the density, a given inertia (about the centre of
/// mass, in the input frame) replaces the computed tensor. The result is shifted to the centre
/// of mass and rotated to the principal axes (Jacobi); each principal axis is paired with the
/// input axis it lies closest to, so an input already in its principal frame is not permuted.
/// Spheres i, j are connected when |c_i - c_j| <= r_i + r_j (touching counts, with a 1e-9
/// relative tolerance); the contact graph must be connected.
/// Throws Error for: no spheres, a negative or non-finite radius, a zero radius unless both
/// mass and inertia are given (point sites; then the centre of mass is the mean of the
/// centres and connectivity is checked only if some radius is positive), a disconnected body.
Shape shape_from_spheres(std::vector<ShapeSphere> spheres, std::optional<double> mass = {},
                         std::optional<Mat3> inertia = {}, double density = 1.0,
                         int resolution = 400);

/// Volume integrals of a union of spheres at unit density: volume, first moment (so the
/// centroid is first_moment / volume) and the inertia tensor about the origin.
struct UnionIntegrals {
  double volume = 0.0;
  Vec3 first_moment;
  Mat3 inertia_about_origin;
};

/// Deterministic quadrature: a resolution x resolution midpoint grid of columns along z over
/// the bounding box in x, y; along each column the union of the spheres' chords is found
/// exactly (sorted, merged intervals), so z is integrated exactly and only x, y are sampled.
/// Relative volume error is about 1e-5 for one sphere at resolution 400 (see the tests).
UnionIntegrals union_integrals(const std::vector<ShapeSphere>& spheres, int resolution = 400);
double union_volume(const std::vector<ShapeSphere>& spheres, int resolution = 400);

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: returns the
/// eigenvalues, and `vectors` gets the eigenvectors as columns (a proper rotation).
Vec3 symmetric_eigen(const Mat3& a, Mat3& vectors);

}  // namespace mesopart
