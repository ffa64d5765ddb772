// HardPolyhedronMD: exact event-driven MD of N identical hard convex polyhedra that are spherical
// tops (cubes), in a periodic box: free flight with constant angular velocity between elastic
// collisions, predicted by conservative advancement (predict_collision), on the EventQueue and
// EventCellGrid of the hard-sphere engine, with delayed state updates and the molecular virial.
#pragma once
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/events/convex_polyhedron.hpp"
#include "mesopart/events/event_cell_grid.hpp"
#include "mesopart/events/event_engine_core.hpp"
#include "mesopart/events/event_queue.hpp"
#include "mesopart/events/polyhedron_contact.hpp"

namespace mesopart {

struct HardPolyhedronOptions {
  /// Contact tolerance as a fraction of the shape's size (its circumradius R): a contact is
  /// declared when the gap is <= contact_tolerance * R, and a penetration deeper than that is an
  /// error. 1e-10 sits ~5 orders above the round-off of the gap (~1e-15 of the box) so that
  /// touching-and-separating pairs are always recognised, and ~10 below the size, so that the
  /// collision times and virial it biases are off by far less than their statistical errors.
  double contact_tolerance = 1e-10;
  /// Distance evaluations one predict_collision call may spend before it hands back a partial
  /// answer (checked_until); the engine then schedules a re-check of the pair there. 1 makes the
  /// search lazy: each conservative-advancement step is its own event, so the steps of a pair
  /// that a third body's collision invalidates first are never computed. Measured at phi = 0.4,
  /// N = 512: 6.9k collisions/s with 1, 5.3k with 3, 2.7k with 16, 1.7k with 200.
  int max_iterations = 1;
  /// Cap on cells per axis (0: none); 1 makes every body a neighbour of every other (tests).
  int max_cells_per_axis = 0;
  /// The queue is compacted when it holds more than this many events per body.
  double queue_events_per_particle = 8.0;
};

/// The explicit start: one entry per body in each list (all the same length).
struct HardPolyhedronStart {
  std::vector<Vec3> positions;     ///< centres of mass (anywhere: wrapped into the box)
  std::vector<Quat> orientations;  ///< body -> space (normalised here)
  std::vector<Vec3> velocities;
  std::vector<Vec3> angular_velocities;  ///< space frame
};

/// The paper's start: n^3 aligned bodies on a simple-cubic lattice filling a cubic box at
/// packing fraction phi (each body in the middle of its lattice cell), random velocities and
/// angular velocities at kT. Aligned cubes fit at any phi < 1; the fluid is then melted at that
/// phi by running (no compression happens).
struct LatticeStartParams {
  int bodies_per_axis = 4;
  double packing_fraction = 0.3;
  double kT = 1.0;
  std::uint64_t seed = 1;
  double mass = 1.0;  ///< of each cube (the inertia follows: a solid cube, m a^2 / 6)
};

/// One collision, for observers: time, the pair (body indices), the impulse on a (b gets its
/// negative), the contact (point, normal a -> b) and R_a - R_b (nearest image) at contact.
struct PolyhedronCollisionRecord {
  double time = 0.0;
  std::uint32_t a = 0, b = 0;
  Vec3 impulse_on_a{};
  Vec3 contact_point{};
  Vec3 normal{};
  Vec3 separation{};
};

/// Running (run_until, run_collisions, reset_statistics), the clock, the collision statistics
/// (collisions, virial, compressibility_factor, pressure) and the queue diagnostics are
/// EventEngineCore's; what is here is the rigid-body physics around them.
class HardPolyhedronMD : public EventEngineCore<HardPolyhedronMD> {
 public:
  /// Bodies of `shape` (body origin = com) and `mass` each, in the periodic `box`, at time 0.
  /// Throws Error for: a shape that is not a spherical top (anisotropic inertia: constant omega
  /// would not be its free flight), a non-positive mass, no bodies or lists of unequal length,
  /// non-finite input, a box shorter than twice the circumscribed diameter on some axis, a
  /// packing fraction above 1, or two bodies overlapping (naming both and the depth).
  HardPolyhedronMD(const ConvexPolyhedron& shape, double mass, const Box& box,
                   const HardPolyhedronStart& start, HardPolyhedronOptions options = {});

  /// N = n^3 cubes of edge `edge` and mass `params.mass` from the lattice start (see
  /// LatticeStartParams): velocities and angular velocities Gaussian from CounterRng(seed,
  /// initial_velocities, 0, body index), total momentum removed, then translation and rotation each
  /// rescaled so that T_trans = T_rot = kT exactly. Throws Error for phi outside (0, 1) or n < 1.
  static HardPolyhedronMD cube_lattice(double edge, const LatticeStartParams& params,
                                       HardPolyhedronOptions options = {});

  // ---- running ----
  /// Brings every body to time() (positions and orientations; trajectories unchanged).
  void synchronise();
  void set_collision_observer(std::function<void(const PolyhedronCollisionRecord&)> observer) {
    observer_ = std::move(observer);
  }

  // ---- state (at time()) ----
  const ConvexPolyhedron& shape() const { return shape_; }
  double mass() const { return mass_; }
  /// The moment of inertia (the same about every axis: a spherical top).
  double moment_of_inertia() const { return inertia_; }
  double packing_fraction() const;
  /// Centres x_i + image_i L (for the MSD and the centre-of-mass RDF).
  std::vector<Vec3> unwrapped_positions() const;
  /// Centres wrapped into the box, with the image counters that unwrap them.
  std::vector<Vec3> wrapped_positions() const;
  const std::vector<Image>& images() const { return image_; }
  std::vector<Quat> orientations() const;
  std::vector<Vec3> velocities() const;
  std::vector<Vec3> angular_velocities() const;
  /// Throws Error naming the pair, the depth and the time if two bodies penetrate deeper than
  /// the contact tolerance. O(N) with the cell grid (separating axis test per close pair).
  void check_no_overlaps() const;

  // ---- observables (kB = 1) ----
  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  double kinetic_energy() const {
    return translational_kinetic_energy() + rotational_kinetic_energy();
  }
  Vec3 momentum() const;
  /// About the origin: sum m R_i x v_i (unwrapped centres) + I omega_i. Conserved by collisions;
  /// periodic wrapping breaks it only for collisions across the box faces (use a large box).
  Vec3 angular_momentum() const;
  /// kT = 2 (K_trans + K_rot) / (6N - 3): the total momentum is conserved (3 dof fewer).
  double temperature() const;
  /// 2 K_trans / (3N - 3) and 2 K_rot / (3N); equal in equilibrium (equipartition).
  double translational_temperature() const;
  double rotational_temperature() const;

  // ---- diagnostics ----
  /// Pair re-checks scheduled because predict_collision reached its iteration cap.
  std::uint64_t rechecks() const { return rechecks_; }
  /// predict_collision calls made that passed the bounding-sphere filter, and the distance
  /// evaluations (conservative-advancement steps) they spent: the cost of the engine.
  std::uint64_t prediction_calls() const { return prediction_calls_; }
  std::uint64_t prediction_iterations() const { return prediction_iterations_; }
  /// Absolute contact tolerance (contact_tolerance * circumradius).
  double tolerance() const { return tolerance_; }

  // ---- checkpoints ----
  /// Writes the whole engine state verbatim: clock, every body's flight (centre and
  /// orientation at its last update, velocity, angular velocity), images, counters, the cell
  /// grid with its member order, the event queue in its heap order, statistics and
  /// diagnostics. Nothing is re-predicted, so saving never changes the run, and an engine that
  /// loads the state goes on exactly (bit for bit) as this one does.
  void save_state(ByteWriter& out) const;
  /// Replaces this engine's state with one save_state wrote. This engine must have been built
  /// from the same input: the same body count, box, shape (volume and circumradius), mass and
  /// the options that shape the events (contact_tolerance, max_iterations, max_cells_per_axis,
  /// queue_events_per_particle); otherwise it throws Error (where "checkpoint") saying what
  /// differs. Overlaps are checked after loading.
  void load_state(ByteReader& in);

 private:
  friend class EventEngineCore<HardPolyhedronMD>;
  // Compaction at a fixed queue length, as the checkpoint format (HardPolyhedronMD/1, which
  // holds no threshold) and the recorded trajectories assume.
  static constexpr bool kGrowCompactionLimit = false;

  enum EventKind : std::uint16_t { kCollision = 0, kRecheck = 2 };  // 1: the core's kCellCrossing

  // What a prediction reads of a body, packed together (neighbours are visited at random).
  struct alignas(64) Flight {
    Vec3 x;         ///< centre at t_last, inside (up to round-off) its grid cell
    double t_last;  ///< the time x and q refer to
    Vec3 v;
    Quat q;  ///< orientation at t_last
    Vec3 w;  ///< space-frame angular velocity, constant between collisions
  };

  /// The flight of body i from time_ on (time 0 = time_), its centre moved by shift * L.
  FreeFlight flight_now(std::uint32_t i, const CellCoord& shift) const;
  Vec3 position_at(std::uint32_t i, double t) const {
    return flight_[i].x + (t - flight_[i].t_last) * flight_[i].v;
  }
  Quat orientation_at(std::uint32_t i, double t) const;
  void advance(std::uint32_t i, double t);
  void rebuild();
  void predict_all();
  /// Schedules i's collisions (or re-checks) with everything in its 27 neighbour (cell, image)s
  /// before the next crossing of either; skips `exclude`.
  void predict(std::uint32_t i, std::uint32_t exclude);
  /// Predicts the pair (i, j at shift) over [time_, min of their next crossings] and pushes a
  /// collision or a re-check event.
  void predict_pair(std::uint32_t i, std::uint32_t j, const CellCoord& shift);
  /// A collision or a re-check; returns the collisions it counts towards run_collisions (a
  /// collision event whose pair no longer approaches counts none).
  std::uint64_t handle_pair_event(const Event& event);
  void collide(const Event& event);
  void recheck(const Event& event);

  ConvexPolyhedron shape_;
  double mass_ = 1.0;
  double inertia_ = 1.0;
  Mat3 body_inertia_;
  HardPolyhedronOptions options_;
  double tolerance_ = 0.0;
  double reach_ = 0.0;  ///< 2 R: no contact between centres farther apart

  std::vector<Flight> flight_;  // (image_, counter_ and next_crossing_ are the core's)

  std::uint64_t rechecks_ = 0, prediction_calls_ = 0, prediction_iterations_ = 0;
  std::function<void(const PolyhedronCollisionRecord&)> observer_;
};

// Instantiated in hard_polyhedron_md.cpp, with the physics the loop inlines.
extern template class EventEngineCore<HardPolyhedronMD>;

}  // namespace mesopart
