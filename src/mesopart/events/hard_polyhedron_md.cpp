#include "mesopart/events/hard_polyhedron_md.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/events/engine_state.hpp"
#include "mesopart/events/event_engine_core_impl.hpp"
#include "mesopart/events/polyhedron_contact.hpp"

namespace mesopart {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr const char* kWhere = "hard-polyhedron MD";

// A periodic shift (each component -1, 0, 1) in an Event's 16-bit detail field.
std::int16_t encode_shift(const CellCoord& s) {
  return static_cast<std::int16_t>(9 * (s[0] + 1) + 3 * (s[1] + 1) + (s[2] + 1));
}
CellCoord decode_shift(std::int16_t code) {
  return {code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1};
}

/// Whether |d + v t| <= reach for some t in [0, t_max]: the bounding spheres can meet. The cheap
/// filter before building the neighbour's orientation and calling predict_collision.
bool spheres_meet(const Vec3& d, const Vec3& v, double reach, double t_max) {
  const double c = norm2(d) - reach * reach;
  if (c <= 0.0) return true;
  const double b = dot(d, v);
  if (b >= 0.0) return false;
  const double a = norm2(v);
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  return c / (-b + std::sqrt(disc)) <= t_max;  // the entry root, without cancellation
}

/// predict_collision, with an overlap it meets reported by body indices and engine time.
PredictedContact predict_pair_contact(const ConvexPolyhedron& shape, const FreeFlight& fa,
                                      const FreeFlight& fb, double t_max, double tolerance,
                                      int max_iterations, std::uint32_t i, std::uint32_t j,
                                      double now) {
  try {
    return predict_collision(shape, fa, shape, fb, t_max, tolerance, max_iterations);
  } catch (const Error& e) {
    throw Error(fmt::format("bodies {} and {} overlap ({})", i, j, e.message()),
                fmt::format("{} at time {:.15g}", kWhere, now),
                "a contact was missed or the start overlaps: please report this with the seed");
  }
}

}  // namespace

HardPolyhedronMD::HardPolyhedronMD(const ConvexPolyhedron& shape, double mass, const Box& box,
                                   const HardPolyhedronStart& start, HardPolyhedronOptions options)
    : EventEngineCore(kWhere, box, 0.0), shape_(shape), mass_(mass), options_(options) {
  if (!(mass > 0.0) || !std::isfinite(mass))
    throw Error(fmt::format("mass {} is not a positive finite number", mass), kWhere);
  body_inertia_ = shape_.inertia_tensor(mass_);
  inertia_ = body_inertia_(0, 0);
  double off_diagonal = 0.0, spread = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (r != c) off_diagonal = std::max(off_diagonal, std::abs(body_inertia_(r, c)));
      if (r == c) spread = std::max(spread, std::abs(body_inertia_(r, c) - inertia_));
    }
  if (off_diagonal > 1e-9 * inertia_ || spread > 1e-9 * inertia_)
    throw Error(
        fmt::format("the shape is not a spherical top: its inertia tensor has diagonal "
                    "({:.6g}, {:.6g}, {:.6g}) and off-diagonal up to {:.3g}",
                    body_inertia_(0, 0), body_inertia_(1, 1), body_inertia_(2, 2), off_diagonal),
        kWhere,
        "this engine flies bodies with constant angular velocity between collisions, "
        "which is exact only for isotropic inertia (cubes, regular polyhedra)");
  const std::size_t n = start.positions.size();
  if (n == 0) throw Error("no bodies", kWhere, "give at least one position");
  if (start.orientations.size() != n || start.velocities.size() != n ||
      start.angular_velocities.size() != n)
    throw Error(fmt::format("the start lists have unequal lengths: {} positions, {} orientations, "
                            "{} velocities, {} angular velocities",
                            n, start.orientations.size(), start.velocities.size(),
                            start.angular_velocities.size()),
                kWhere);
  for (int d = 0; d < 3; ++d)
    if (!box_.periodic(d))
      throw Error(fmt::format("axis {} is not periodic; the hard-polyhedron engine simulates "
                              "periodic boxes only, with no walls",
                              "xyz"[d]),
                  kWhere, "make every axis of the box periodic");
  tolerance_ = options_.contact_tolerance * shape_.circumradius();
  if (!(tolerance_ > 0.0))
    throw Error(fmt::format("contact_tolerance {} is not positive", options_.contact_tolerance),
                kWhere);
  reach_ = 2.0 * shape_.circumradius();
  require_box_fits(reach_, "circumscribed diameter",
                   "use a larger box (more bodies) or smaller bodies");

  flight_.resize(n);
  image_.assign(n, Image{0, 0, 0});
  for (std::size_t i = 0; i < n; ++i) {
    const Quat q = start.orientations[i];
    if (!is_finite(start.positions[i]) || !is_finite(start.velocities[i]) ||
        !is_finite(start.angular_velocities[i]) || !std::isfinite(q.w) || !(norm(q) > 0.0))
      throw Error("non-finite position, velocity, angular velocity or orientation",
                  fmt::format("{} (body {})", kWhere, i));
    flight_[i] = {start.positions[i], 0.0, start.velocities[i], normalised(q),
                  start.angular_velocities[i]};
  }
  counter_.assign(n, 0);
  next_crossing_.assign(n, kInfinity);

  const double phi = packing_fraction();
  if (phi > 1.0)
    throw Error(fmt::format("packing fraction {:.6f} is above 1 (space filling)", phi), kWhere,
                "the bodies must overlap: check the box and the shape size");
  grid_.reset(box_, reach_ * kCellWidthMargin, options_.max_cells_per_axis, n);
  for (std::uint32_t i = 0; i < n; ++i) {
    box_.wrap(flight_[i].x, image_[i]);
    grid_.insert(i, grid_.coordinate_of(flight_[i].x));
  }
  check_no_overlaps();
  predict_all();
  reset_statistics();
}

HardPolyhedronMD HardPolyhedronMD::cube_lattice(double edge, const LatticeStartParams& params,
                                                HardPolyhedronOptions options) {
  const double phi = params.packing_fraction;
  if (!(phi > 0.0) || !(phi < 1.0))
    throw Error(fmt::format("packing fraction {} is outside (0, 1)", phi), kWhere,
                "aligned cubes fill space at 1; a fluid needs much less");
  if (params.bodies_per_axis < 1)
    throw Error(fmt::format("bodies_per_axis {} is below 1", params.bodies_per_axis), kWhere);
  if (!(params.kT > 0.0) || !std::isfinite(params.kT))
    throw Error(fmt::format("kT {} is not positive", params.kT), kWhere);
  if (!(params.mass > 0.0) || !std::isfinite(params.mass))
    throw Error(fmt::format("mass {} is not a positive finite number", params.mass), kWhere);
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(edge);
  const int per_axis = params.bodies_per_axis;
  const double spacing = edge / std::cbrt(phi);
  const Box box = Box::cube(per_axis * spacing);
  const double mass = params.mass;
  const double inertia = cube.inertia_tensor(mass)(0, 0);

  HardPolyhedronStart start;
  const auto n = static_cast<std::size_t>(per_axis) * per_axis * per_axis;
  for (int ix = 0; ix < per_axis; ++ix)
    for (int iy = 0; iy < per_axis; ++iy)
      for (int iz = 0; iz < per_axis; ++iz) {
        start.positions.push_back(
            {(ix + 0.5) * spacing, (iy + 0.5) * spacing, (iz + 0.5) * spacing});
        start.orientations.push_back(Quat::identity());
      }
  Vec3 total{};
  for (std::size_t i = 0; i < n; ++i) {
    CounterRng rng(params.seed, StreamId::initial_velocities, 0, i);
    const Vec3 v{rng.normal(), rng.normal(), rng.normal()};
    const Vec3 w{rng.normal(), rng.normal(), rng.normal()};
    start.velocities.push_back(v * std::sqrt(params.kT / mass));
    start.angular_velocities.push_back(w * std::sqrt(params.kT / inertia));
    total += start.velocities.back();
  }
  double k_trans = 0.0, k_rot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    start.velocities[i] -= total / static_cast<double>(n);
    k_trans += 0.5 * mass * norm2(start.velocities[i]);
    k_rot += 0.5 * inertia * norm2(start.angular_velocities[i]);
  }
  const double dof_trans = 3.0 * static_cast<double>(n) - 3.0;
  const double dof_rot = 3.0 * static_cast<double>(n);
  // One body has no translational temperature (its momentum is zero): leave it at rest.
  const double scale_trans = k_trans > 0.0 ? std::sqrt(0.5 * dof_trans * params.kT / k_trans) : 0.0;
  const double scale_rot = std::sqrt(0.5 * dof_rot * params.kT / k_rot);
  for (std::size_t i = 0; i < n; ++i) {
    start.velocities[i] *= scale_trans;
    start.angular_velocities[i] *= scale_rot;
  }
  return HardPolyhedronMD(cube, mass, box, start, options);
}

// ---- flights ----

Quat HardPolyhedronMD::orientation_at(std::uint32_t i, double t) const {
  const Flight& f = flight_[i];
  const double dt = t - f.t_last;
  if (dt == 0.0) return f.q;
  return normalised(from_axis_angle(f.w, norm(f.w) * dt) * f.q);
}

FreeFlight HardPolyhedronMD::flight_now(std::uint32_t i, const CellCoord& shift) const {
  return {position_at(i, time_) + scaled_shift(shift, box_.lengths()), flight_[i].v,
          orientation_at(i, time_), flight_[i].w};
}

void HardPolyhedronMD::advance(std::uint32_t i, double t) {
  Flight& f = flight_[i];
  if (t == f.t_last) return;
  f.q = orientation_at(i, t);
  f.x += (t - f.t_last) * f.v;
  f.t_last = t;
}

void HardPolyhedronMD::synchronise() {
  for (std::uint32_t i = 0; i < size(); ++i) advance(i, time_);
}

// ---- prediction ----

void HardPolyhedronMD::predict_all() {
  restart_queue();
  for (std::uint32_t i = 0; i < size(); ++i)
    for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
      if (j > i) predict_pair(i, j, shift);
    });
}

void HardPolyhedronMD::predict(std::uint32_t i, std::uint32_t exclude) {
  for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
    if (j != i && j != exclude) predict_pair(i, j, shift);
  });
}

void HardPolyhedronMD::predict_pair(std::uint32_t i, std::uint32_t j, const CellCoord& shift) {
  // A contact after either one's next crossing is found again at that crossing (which
  // re-predicts everything of the crossing body), so the horizon keeps the heap small.
  const double horizon = std::min(next_crossing_[i], next_crossing_[j]) - time_;
  if (!(horizon >= 0.0)) return;
  const Vec3 d =
      position_at(j, time_) + scaled_shift(shift, box_.lengths()) - position_at(i, time_);
  if (!spheres_meet(d, flight_[j].v - flight_[i].v, reach_, horizon)) return;
  const PredictedContact c =
      predict_pair_contact(shape_, flight_now(i, {0, 0, 0}), flight_now(j, shift), horizon,
                           tolerance_, options_.max_iterations, i, j, time_);
  ++prediction_calls_;
  prediction_iterations_ += static_cast<std::uint64_t>(c.iterations);
  if (c.found) {
    queue_.push({time_ + c.time, i, j, counter_[i], counter_[j], kCollision, encode_shift(shift)});
  } else if (c.checked_until < horizon) {
    // A re-check at the same instant would repeat this call exactly: refuse to spin.
    if (!(c.checked_until > 0.0))
      throw Error(fmt::format("the contact search of bodies {} and {} made no progress", i, j),
                  fmt::format("{} at time {:.15g}", kWhere, time_),
                  "please report this with the seed");
    ++rechecks_;
    queue_.push(
        {time_ + c.checked_until, i, j, counter_[i], counter_[j], kRecheck, encode_shift(shift)});
  }
}

// ---- events ----

std::uint64_t HardPolyhedronMD::handle_pair_event(const Event& event) {
  if (event.kind == kRecheck) {
    recheck(event);
    return 0;
  }
  const std::uint64_t before = collisions_;
  collide(event);
  return collisions_ - before;
}

void HardPolyhedronMD::collide(const Event& event) {
  const std::uint32_t i = event.a, j = event.b;
  const CellCoord shift = decode_shift(event.detail);
  advance(i, time_);
  advance(j, time_);
  const FreeFlight fa = flight_now(i, {0, 0, 0}), fb = flight_now(j, shift);
  // The contact as predict_collision sees it at this instant (the same geometry and approach
  // test as when the event was predicted); none if round-off moved the gap above tolerance.
  const PredictedContact c = predict_pair_contact(shape_, fa, fb, 0.0, tolerance_, 1, i, j, time_);
  if (c.found) {
    CollidingBody a{mass_, space_inverse_inertia(body_inertia_, fa.orientation), fa.position,
                    fa.velocity, fa.angular_velocity};
    CollidingBody b{mass_, space_inverse_inertia(body_inertia_, fb.orientation), fb.position,
                    fb.velocity, fb.angular_velocity};
    const double j_n = resolve_collision(a, b, c.contact, 1.0);
    if (j_n > 0.0) {
      flight_[i].v = a.velocity;
      flight_[i].w = a.angular_velocity;
      flight_[j].v = b.velocity;
      flight_[j].w = b.angular_velocity;
      const Vec3 impulse_on_a = -j_n * c.contact.normal;
      const Vec3 separation = fa.position - fb.position;
      virial_sum_ += dot(separation, impulse_on_a);
      ++collisions_;
      ++total_collisions_;
      if (observer_)
        observer_({time_, i, j, impulse_on_a, c.contact.point, c.contact.normal, separation});
    }
  }
  ++counter_[i];
  ++counter_[j];
  predict_crossing(i);
  predict_crossing(j);
  // The pair is re-predicted too (from j's side): after a rotating contact it may meet again.
  predict(i, j);
  predict(j, Event::no_particle);
}

void HardPolyhedronMD::recheck(const Event& event) {
  // Trajectories are unchanged (the counters say so): continue the search from here.
  predict_pair(event.a, event.b, decode_shift(event.detail));
}

// ---- state and observables ----

double HardPolyhedronMD::packing_fraction() const {
  return static_cast<double>(size()) * shape_.volume() / box_.volume();
}

std::vector<Vec3> HardPolyhedronMD::unwrapped_positions() const {
  std::vector<Vec3> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = box_.unwrap(position_at(i, time_), image_[i]);
  return out;
}

std::vector<Vec3> HardPolyhedronMD::wrapped_positions() const {
  std::vector<Vec3> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = position_at(i, time_);
  return out;
}

std::vector<Quat> HardPolyhedronMD::orientations() const {
  std::vector<Quat> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = orientation_at(i, time_);
  return out;
}

std::vector<Vec3> HardPolyhedronMD::velocities() const {
  std::vector<Vec3> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = flight_[i].v;
  return out;
}

std::vector<Vec3> HardPolyhedronMD::angular_velocities() const {
  std::vector<Vec3> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = flight_[i].w;
  return out;
}

void HardPolyhedronMD::check_no_overlaps() const {
  const Vec3 lengths = box_.lengths();
  for (std::uint32_t i = 0; i < size(); ++i) {
    const BodyPose pose_i{position_at(i, time_), orientation_at(i, time_)};
    for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
      if (j <= i) return;
      const BodyPose pose_j{position_at(j, time_) + scaled_shift(shift, lengths),
                            orientation_at(j, time_)};
      if (norm(pose_j.position - pose_i.position) > reach_) return;
      const AxisSeparation s = overlap(shape_, pose_i, shape_, pose_j);
      if (s.overlapping && -s.separation > tolerance_)
        throw Error(
            fmt::format("bodies {} and {} overlap: penetration depth {:.6g} (tolerance "
                        "{:.3g}), centres {:.9g} apart",
                        i, j, -s.separation, tolerance_, norm(pose_j.position - pose_i.position)),
            fmt::format("{} at time {:.15g}", kWhere, time_),
            "hard bodies may touch but never overlap; move them apart");
    });
  }
}

double HardPolyhedronMD::translational_kinetic_energy() const {
  double sum = 0.0;
  for (const Flight& f : flight_) sum += norm2(f.v);
  return 0.5 * mass_ * sum;
}

double HardPolyhedronMD::rotational_kinetic_energy() const {
  double sum = 0.0;
  for (const Flight& f : flight_) sum += norm2(f.w);
  return 0.5 * inertia_ * sum;
}

Vec3 HardPolyhedronMD::momentum() const {
  Vec3 sum{};
  for (const Flight& f : flight_) sum += f.v;
  return mass_ * sum;
}

Vec3 HardPolyhedronMD::angular_momentum() const {
  Vec3 sum{};
  const std::vector<Vec3> r = unwrapped_positions();
  for (std::uint32_t i = 0; i < size(); ++i)
    sum += mass_ * cross(r[i], flight_[i].v) + inertia_ * flight_[i].w;
  return sum;
}

double HardPolyhedronMD::temperature() const {
  const double dof = 6.0 * static_cast<double>(size()) - 3.0;
  return 2.0 * kinetic_energy() / dof;
}

double HardPolyhedronMD::translational_temperature() const {
  const double dof = 3.0 * static_cast<double>(size()) - 3.0;
  return dof > 0.0 ? 2.0 * translational_kinetic_energy() / dof : 0.0;
}

double HardPolyhedronMD::rotational_temperature() const {
  return 2.0 * rotational_kinetic_energy() / (3.0 * static_cast<double>(size()));
}

// ---- checkpoints ----

namespace {

constexpr const char* kStateTag = "HardPolyhedronMD/1";
using engine_state::kResumeHint;

}  // namespace

void HardPolyhedronMD::save_state(ByteWriter& out) const {
  save_preamble(out, kStateTag);
  out.put(shape_.volume());
  out.put(shape_.circumradius());
  out.put(mass_);
  out.put(options_.contact_tolerance);
  out.put<std::int32_t>(options_.max_iterations);
  out.put<std::int32_t>(options_.max_cells_per_axis);
  out.put(options_.queue_events_per_particle);
  out.put(time_);
  for (const Flight& f : flight_) {  // field by field: the padding of Flight is not state
    out.put(f.x);
    out.put(f.t_last);
    out.put(f.v);
    out.put(f.q);
    out.put(f.w);
  }
  out.put_vector(image_);
  save_counters(out);
  save_calendar(out);
  save_statistics(out, {rechecks_, prediction_calls_, prediction_iterations_});
}

void HardPolyhedronMD::load_state(ByteReader& in) {
  check_preamble(in, kStateTag, "hard-polyhedron", "bodies");
  const double volume = in.get<double>(), circumradius = in.get<double>();
  if (volume != shape_.volume() || circumradius != shape_.circumradius())
    throw Error(fmt::format("the checkpoint's bodies have volume {:.17g} and circumradius "
                            "{:.17g}, the input's {:.17g} and {:.17g}",
                            volume, circumradius, shape_.volume(), shape_.circumradius()),
                "checkpoint", kResumeHint);
  const double mass = in.get<double>();
  if (mass != mass_)
    throw Error(
        fmt::format("the checkpoint's bodies have mass {:.17g}, the input's {:.17g}", mass, mass_),
        "checkpoint", kResumeHint);
  const double contact_tolerance = in.get<double>();
  const auto max_iterations = in.get<std::int32_t>();
  const auto max_cells = in.get<std::int32_t>();
  const double events_per_particle = in.get<double>();
  if (contact_tolerance != options_.contact_tolerance ||
      max_iterations != options_.max_iterations || max_cells != options_.max_cells_per_axis ||
      events_per_particle != options_.queue_events_per_particle)
    throw Error(fmt::format("the checkpoint was written with contact_tolerance = {}, "
                            "max_iterations = {}, max_cells_per_axis = {}, "
                            "queue_events_per_particle = {}; this engine has {}, {}, {}, {}",
                            contact_tolerance, max_iterations, max_cells, events_per_particle,
                            options_.contact_tolerance, options_.max_iterations,
                            options_.max_cells_per_axis, options_.queue_events_per_particle),
                "checkpoint", "resume with the engine options that wrote the checkpoint");
  CoreCheckpoint core;
  core.time = in.get<double>();
  std::vector<Flight> flight(size());
  for (Flight& f : flight) {
    f.x = in.get<Vec3>();
    f.t_last = in.get<double>();
    f.v = in.get<Vec3>();
    f.q = in.get<Quat>();
    f.w = in.get<Vec3>();
  }
  core.image = in.get_vector<Image>();
  load_counters(in, core);
  if (core.image.size() != size() || core.counter.size() != size() ||
      core.next_crossing.size() != size())
    throw Error("the checkpoint's per-body lists have the wrong length", "checkpoint",
                "the checkpoint is corrupt or from another version");
  load_calendar(in, core);
  std::uint64_t counts[3];
  load_statistics(in, core, counts);

  commit(std::move(core));
  flight_ = std::move(flight);
  rechecks_ = counts[0];
  prediction_calls_ = counts[1];
  prediction_iterations_ = counts[2];
  check_no_overlaps();
}

// The shared event loop, compiled here with the collisions and predictions it inlines.
template class EventEngineCore<HardPolyhedronMD>;

}  // namespace mesopart
