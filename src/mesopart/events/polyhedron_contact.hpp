// Two-body collision physics of hard convex polyhedra for event-driven MD, as pure functions:
// the separating axis test, the distance of two separated bodies (GJK, with an exact feature
// search as its slow twin), the first contact time of two bodies in free flight (conservative
// advancement) and the elastic impulse that resolves a contact. All vectors are space-frame.
#pragma once
#include "mesopart/core/box.hpp"
#include "mesopart/core/mat3.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/events/convex_polyhedron.hpp"

namespace mesopart {

/// Where a body is: its com and its orientation (unit, body -> space).
struct BodyPose {
  Vec3 position;
  Quat orientation = Quat::identity();
};

/// A body in free flight from time 0: com position and velocity, orientation and a constant
/// space-frame angular velocity. Constant omega is exact torque-free motion for a spherical top
/// (cubes, regular polyhedra: isotropic inertia); for other shapes it is not their flight.
struct FreeFlight {
  Vec3 position;
  Vec3 velocity;
  Quat orientation = Quat::identity();
  Vec3 angular_velocity;
};

/// The pose at time t: position + velocity t, from_axis_angle(omega, |omega| t) * orientation.
BodyPose pose_at(const FreeFlight& flight, double t);

/// `b` with its position moved to the periodic image nearest to `a` (box.min_image of the
/// separation), so the two-body functions below can run on plain distances.
FreeFlight nearest_image(const Box& box, const FreeFlight& a, FreeFlight b);

/// The result of the separating axis test over the face normals of both bodies and the cross
/// products of their edge directions.
struct AxisSeparation {
  bool overlapping = false;
  /// The largest gap over the axes: > 0 is a separating distance along `axis` (a lower bound
  /// of the Euclidean distance, equal to it for vertex-face and edge-edge closest features);
  /// <= 0 is minus the penetration depth (the shortest translation that separates them).
  double separation = 0.0;
  Vec3 axis;  // unit, from a towards b: the best separating (or least penetrating) direction
};
/// Whether a and b overlap, by the separating axis test (exact for convex polyhedra), with the
/// gap or penetration depth along the best axis. 15 axes for two cubes.
AxisSeparation overlap(const ConvexPolyhedron& a, const BodyPose& pose_a, const ConvexPolyhedron& b,
                       const BodyPose& pose_b);

/// The distance between two bodies with lower and upper bounds and the closest points.
struct SeparationDistance {
  bool overlapping = false;  // the solids intersect (then lower = upper = 0)
  double lower = 0.0;        // <= the Euclidean distance, guaranteed (up to round-off)
  double upper = 0.0;        // >= the Euclidean distance: |point_b - point_a|
  Vec3 point_a, point_b;     // closest points found on a and on b
  Vec3 direction;            // unit, from a towards b, along which the gap `lower` was measured
};
/// GJK on the Minkowski difference, stopped when upper - lower <= accuracy (absolute length);
/// near contact (a GJK gap below 1e-6 of the bodies' scale) the lower bound is also raised to
/// the separating-axis gap, which stays exact where GJK's direction is dominated by round-off,
/// and the axis test decides overlap. Farther apart GJK's separating-plane gap is the bound.
SeparationDistance distance(const ConvexPolyhedron& a, const BodyPose& pose_a,
                            const ConvexPolyhedron& b, const BodyPose& pose_b,
                            double accuracy = 1e-12);
/// The slow, obvious twin of distance(): the minimum over every vertex-face and edge-edge
/// feature pair, exact for separated bodies (0 for overlapping ones, found by the axis test).
double feature_distance(const ConvexPolyhedron& a, const BodyPose& pose_a,
                        const ConvexPolyhedron& b, const BodyPose& pose_b);

/// A contact of two touching bodies.
struct ContactGeometry {
  Vec3 point;   // midway between the surfaces; the centroid of the patch for face or edge contacts
  Vec3 normal;  // unit, from a towards b
};
/// The contact of two bodies that touch (gap within feature_tolerance): the normal is the best
/// separating axis (a face normal or an edge x edge direction), the point comes from the features
/// of each body within feature_tolerance of its support plane: a vertex, the crossing of two
/// edges, or the centroid of the overlap of edge and face or face and face.
ContactGeometry contact_geometry(const ConvexPolyhedron& a, const BodyPose& pose_a,
                                 const ConvexPolyhedron& b, const BodyPose& pose_b,
                                 double feature_tolerance);

/// The first contact of two bodies in free flight.
struct PredictedContact {
  bool found = false;
  double time = 0.0;        // the contact time (gap <= tolerance, approaching), if found
  ContactGeometry contact;  // at `time`, if found
  double gap = 0.0;         // the distance (upper bound) at `time`, if found
  /// There is no contact in [0, checked_until): t_max when none was found in [0, t_max], the
  /// contact time when one was, earlier when the iteration cap stopped the search (re-predict
  /// from there).
  double checked_until = 0.0;
  int iterations = 0;  // distance evaluations
};

/// The first time in [0, t_max] at which the bodies come within `tolerance` (absolute length,
/// e.g. 1e-10 of the size) while approaching at the contact point, by conservative advancement
/// from the time their bounding spheres (circumradius about the com) first touch. Each step
/// takes the gap g >= 0 along the best separating direction n (distance()) and advances by the
/// longer of two times that g along the fixed n surely stays above tolerance/2: the linear
/// bound (g - tolerance/2) / (-v_rel.n + |n x omega_a| r_a + |n x omega_b| r_b) (r: a vertex's
/// distance from the spin axis through the com, <= the circumradius R), never shorter
/// than the plain (g - tolerance/2) / (|v_rel| + |omega_a| R_a + |omega_b| R_b), and a
/// quadratic (Taylor) bound per vertex pair that is nearly exact close to contact; so it never
/// steps past a contact. Constant omega is assumed (see FreeFlight). Contacts within tolerance
/// that are separating (as just after a resolved collision) are stepped over, by at most
/// tolerance of approach. Throws Error when the bodies overlap by more than `tolerance` at the
/// start, or for a non-positive tolerance or negative t_max.
PredictedContact predict_collision(const ConvexPolyhedron& a, const FreeFlight& flight_a,
                                   const ConvexPolyhedron& b, const FreeFlight& flight_b,
                                   double t_max, double tolerance, int max_iterations = 10000);

/// One body's dynamic state at a collision (space frame, about the com).
struct CollidingBody {
  double mass = 1.0;
  Mat3 inverse_inertia;  // space frame: R I_body^-1 R^T (space_inverse_inertia)
  Vec3 position;         // com
  Vec3 velocity;
  Vec3 angular_velocity;
};
/// R I_body^-1 R^T for the body-frame inertia tensor and orientation q. Throws Error when the
/// tensor is singular.
Mat3 space_inverse_inertia(const Mat3& body_inertia, const Quat& orientation);

/// Applies the impulse j n to b and -j n to a at contact.point, with
///   j = -(1 + e) (u_rel . n) / (1/m_a + 1/m_b + n . ((I_a^-1 (r_a x n)) x r_a + (b alike)))
/// where u_rel = (v_b + omega_b x r_b) - (v_a + omega_a x r_a) is the relative velocity of the
/// contact points and r = contact.point - position. Returns j (>= 0); a pair that is already
/// separating at the contact (u_rel . n >= 0) is left alone and 0 returned. With
/// restitution e = 1 it conserves momentum, angular momentum and kinetic energy and reverses
/// u_rel . n.
double resolve_collision(CollidingBody& a, CollidingBody& b, const ContactGeometry& contact,
                         double restitution = 1.0);

}  // namespace mesopart
