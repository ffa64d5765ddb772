#include "mesopart/events/hard_sphere_md.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/events/engine_state.hpp"
#include "mesopart/events/event_engine_core_impl.hpp"
#include "mesopart/particles/spatial_sort.hpp"

namespace mesopart {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr const char* kWhere = "hard-sphere MD";

/// Earliest t >= 0 with |d + v t| = sigma + g t, approaching: the roots of
/// A t^2 + 2 B t + C = 0 with A = v.v - g^2, B = d.v - sigma g, C = d.d - sigma^2.
/// g = 0 is the plain hard-sphere case (a collision needs B = r.v < 0). Each root is taken in
/// the form without cancellation. Returns infinity when the pair never meets.
double earliest_contact(const Vec3& d, const Vec3& v, double sigma, double g) {
  const double b = dot(d, v) - sigma * g;
  if (b >= 0.0 && g == 0.0) return kInfinity;  // receding: the common quick exit
  const double a = norm2(v) - g * g;
  double c = norm2(d) - sigma * sigma;
  if (b < 0.0) {
    const double disc = b * b - a * c;
    if (disc < 0.0) return kInfinity;  // only possible for a > 0: the pair misses
    return std::max(0.0, c / (-b + std::sqrt(disc)));
  }
  // Separating (faster than the surfaces grow): they meet again only when growth wins (a < 0).
  if (a >= 0.0) return kInfinity;
  c = std::max(c, 0.0);  // a round-off overlap of a separating pair counts as contact
  return (-b - std::sqrt(b * b - a * c)) / a;
}

}  // namespace

HardSphereMD::HardSphereMD(const System& system, HardSphereOptions options)
    : EventEngineCore(kWhere, system.box, system.time), options_(options) {
  validate_start(system);
  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  flight_.resize(n);
  for (std::size_t i = 0; i < n; ++i) flight_[i] = {p.x[i], time_, p.v[i], p.radius[i]};
  image_.assign(p.image.begin(), p.image.begin() + static_cast<std::ptrdiff_t>(n));
  mass_.assign(p.mass.begin(), p.mass.begin() + static_cast<std::ptrdiff_t>(n));
  tag_.assign(p.tag.begin(), p.tag.begin() + static_cast<std::ptrdiff_t>(n));
  system_tag_ = tag_;
  order_.resize(n);
  rank_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = rank_[i] = i;
  counter_.assign(n, 0);
  next_crossing_.assign(n, kInfinity);
  growth_start_ = time_;

  const double sigma_max = largest_diameter();
  require_box_fits(sigma_max, "largest diameter", "use a larger box or smaller spheres");

  const double phi = packing_fraction();
  const bool mono = monodisperse();
  const double phi_max = mono ? kMonodisperseMaxPackingFraction : 1.0;
  if (phi > phi_max)
    throw Error(fmt::format("packing fraction {:.6f} is above the physical maximum {:.6f} ({})",
                            phi, phi_max, mono ? "pi/sqrt(18) for equal spheres" : "space filling"),
                kWhere, "the spheres must overlap: check the radii and the box");

  rebuild(sigma_max);
  check_no_overlaps();
  reset_statistics();
}

void HardSphereMD::validate_start(const System& system) const {
  const ParticleData& p = system.particles;
  if (p.n_local() == 0) throw Error("no particles", kWhere, "add spheres to the System first");
  for (int d = 0; d < 3; ++d)
    if (!system.box.periodic(d))
      throw Error(fmt::format("axis {} is not periodic; the hard-sphere engine needs a periodic "
                              "box on all three axes (it has no reflecting walls)",
                              "xyz"[d]),
                  kWhere, "make every axis of the box periodic");
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const std::string who = fmt::format("{} (particle tag {})", kWhere, p.tag[i]);
    if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i]))
      throw Error(fmt::format("radius {} is not a positive finite number", p.radius[i]), who);
    if (!(p.mass[i] > 0.0) || !std::isfinite(p.mass[i]))
      throw Error(fmt::format("mass {} is not a positive finite number", p.mass[i]), who);
    if (!is_finite(p.x[i]) || !is_finite(p.v[i]))
      throw Error("non-finite position or velocity", who);
  }
}

bool HardSphereMD::monodisperse() const {
  const double r0 = radius_at(0, time_);
  for (std::size_t i = 0; i < size(); ++i)
    if (std::abs(radius_at(i, time_) - r0) > 1e-12 * r0) return false;
  return true;
}

double HardSphereMD::largest_diameter() const {
  double r_max = 0.0;
  for (std::size_t i = 0; i < size(); ++i) r_max = std::max(r_max, radius_at(i, time_));
  return 2.0 * r_max;
}

void HardSphereMD::rebuild(double min_width) {
  synchronise();
  grid_.reset(box_, min_width * kCellWidthMargin, options_.max_cells_per_axis, size());
  const CellCoord& cells = grid_.cells_per_axis();
  if (!options_.allow_fewer_than_3_cells)
    for (int d = 0; d < 3; ++d)
      if (cells[d] < 3)
        throw Error(fmt::format("only {} cell(s) of the largest diameter {} fit on axis {} "
                                "(box length {}); the cell grid needs at least 3",
                                cells[d], min_width, "xyz"[d], box_.length(d)),
                    kWhere, "use a box at least 3 diameters long, or allow_fewer_than_3_cells");
  for (std::uint32_t i = 0; i < size(); ++i) box_.wrap(flight_[i].x, image_[i]);
  sort_by_cell();
  for (std::uint32_t i = 0; i < size(); ++i) grid_.insert(i, grid_.coordinate_of(flight_[i].x));
  predict_all();
}

namespace {

template <class T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& by) {
  std::vector<T> out(values.size());
  for (std::size_t k = 0; k < by.size(); ++k) out[k] = values[by[k]];
  values = std::move(out);
}

}  // namespace

void HardSphereMD::sort_by_cell() {
  const std::size_t n = size();
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CellCoord c = grid_.coordinate_of(flight_[i].x);
    key[i] = morton_key({static_cast<std::uint32_t>(c[0]), static_cast<std::uint32_t>(c[1]),
                         static_cast<std::uint32_t>(c[2])});
  }
  std::vector<std::uint32_t> by(n);
  for (std::uint32_t i = 0; i < n; ++i) by[i] = i;
  std::stable_sort(by.begin(), by.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  permute(flight_, by);
  permute(image_, by);
  permute(mass_, by);
  permute(tag_, by);
  permute(counter_, by);
  permute(next_crossing_, by);
  permute(order_, by);
  for (std::uint32_t k = 0; k < n; ++k) rank_[order_[k]] = k;
}

void HardSphereMD::predict_all() {
  restart_queue();
  for (std::uint32_t i = 0; i < size(); ++i) {
    const Flight now = flight_now(i);
    for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
      if (j <= i) return;  // each (pair, image) once
      const double t = contact_time(now, j, shift);
      if (t <= std::min(next_crossing_[i], next_crossing_[j]))
        queue_.push({t, i, j, counter_[i], counter_[j], kCollision, 0});
    });
  }
}

void HardSphereMD::predict(std::uint32_t i, std::uint32_t exclude) {
  const Flight now = flight_now(i);
  for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
    if (j == i || j == exclude) return;
    const double t = contact_time(now, j, shift);
    // A contact after either one's next cell crossing is found again at that crossing, which
    // re-predicts everything of the crossing particle: not scheduling it keeps the heap small.
    if (t <= std::min(next_crossing_[i], next_crossing_[j]))
      queue_.push({t, i, j, counter_[i], counter_[j], kCollision, 0});
  });
}

// inline: predict and predict_all call it for every neighbour and must not pay a call for it.
inline double HardSphereMD::contact_time(const Flight& a, std::uint32_t j,
                                         const CellCoord& shift) const {
  const Flight& b = flight_[j];
  const Vec3 d = a.x - (b.x + (time_ - b.t_last) * b.v + scaled_shift(shift, box_.lengths()));
  const double radius_sum = a.radius_start + b.radius_start;
  const double sigma = radius_sum * (1.0 + growth_rate_ * (time_ - growth_start_));
  const double dt = earliest_contact(d, a.v - b.v, sigma, radius_sum * growth_rate_);
  return dt < kInfinity ? time_ + dt : kInfinity;
}

void HardSphereMD::advance(std::uint32_t i, double t) {
  flight_[i].x += (t - flight_[i].t_last) * flight_[i].v;
  flight_[i].t_last = t;
}

void HardSphereMD::synchronise() {
  for (std::uint32_t i = 0; i < size(); ++i) advance(i, time_);
}

void HardSphereMD::collide(const Event& event) {
  const std::uint32_t i = event.a, j = event.b;
  advance(i, time_);
  advance(j, time_);
  // At contact |d| = sigma <= L/2, so the nearest image is the colliding one.
  const Vec3 d = box_.min_image(flight_[i].x - flight_[j].x);
  const Vec3 n = d / norm(d);
  const double growth = (flight_[i].radius_start + flight_[j].radius_start) * growth_rate_;
  const double normal_speed =
      dot(flight_[i].v - flight_[j].v, n);  // d|r_ij|/dt, < growth when approaching
  ++counter_[i];
  ++counter_[j];
  if (normal_speed < growth) {
    // Elastic reflection off the (growing) contact surface: the normal relative velocity
    // relative to the surface speed changes sign, v_n' - g = -(v_n - g).
    const double reduced_mass = mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
    const Vec3 impulse = (2.0 * reduced_mass * (growth - normal_speed)) * n;
    flight_[i].v += impulse / mass_[i];
    flight_[j].v -= impulse / mass_[j];
    virial_sum_ += dot(d, impulse);
    ++collisions_;
    ++total_collisions_;
    if (observer_) observer_({time_, tag_[i], tag_[j], impulse, d});
  }
  // Both crossings first: each one's prediction needs the other's next crossing time.
  predict_crossing(i);
  predict_crossing(j);
  // Without growth the pair just separated; with growth it may meet again (i predicts it).
  predict(i, growth_rate_ > 0.0 ? Event::no_particle : j);
  predict(j, i);
}

void HardSphereMD::rescale_velocities(double kT) {
  if (!(kT > 0.0) || !std::isfinite(kT))
    throw Error(fmt::format("target temperature {} is not positive", kT), kWhere);
  synchronise();
  double total_mass = 0.0;
  for (const double m : mass_) total_mass += m;
  const Vec3 drift = momentum() / total_mass;
  for (auto& f : flight_) f.v -= drift;
  const double current = temperature();
  if (!(current > 0.0))
    throw Error("no thermal motion to rescale (all spheres move together or are at rest)", kWhere,
                "give the spheres Maxwell-Boltzmann velocities first");
  const double scale = std::sqrt(kT / current);
  for (auto& f : flight_) f.v *= scale;
  predict_all();
  reset_statistics();
}

CompressionResult HardSphereMD::compress(const CompressionParams& params) {
  const double phi_start = packing_fraction();
  const bool mono = monodisperse();
  const double phi_max = mono ? kMonodisperseMaxPackingFraction : 1.0;
  const double target = params.target_packing_fraction;
  if (!(target <= phi_max))
    throw Error(fmt::format("target packing fraction {} is above the physical maximum {:.4f} "
                            "({})",
                            target, phi_max,
                            mono ? "pi/sqrt(18), the densest packing of equal spheres"
                                 : "space filling; mixtures jam well below it"),
                kWhere, "random packings jam near 0.64; the fluid freezes above 0.494");
  if (!(target > phi_start))
    throw Error(
        fmt::format("target packing fraction {} is not above the current {}", target, phi_start),
        kWhere);
  if (!(params.diameter_growth_rate > 0.0))
    throw Error(fmt::format("diameter_growth_rate {} is not positive", params.diameter_growth_rate),
                kWhere);
  const double scale = std::cbrt(target / phi_start);  // final radius / start radius
  const double sigma_start = largest_diameter();
  const double sigma_final = sigma_start * scale;
  for (int d = 0; d < 3; ++d)
    if (box_.length(d) < 2.0 * sigma_final)
      throw Error(fmt::format("at packing fraction {} the largest diameter {} exceeds half the "
                              "box length {} on axis {}",
                              target, sigma_final, box_.length(d), "xyz"[d]),
                  kWhere, "use more particles");

  rescale_velocities(params.kT);
  const std::uint64_t collisions_before = total_collisions_;
  const double t_start = time_;
  const double gamma = params.diameter_growth_rate / sigma_start;  // relative growth per time
  const double t_end = t_start + (scale - 1.0) / gamma;
  for (std::size_t i = 0; i < size(); ++i) flight_[i].radius_start = radius_at(i, time_);
  growth_start_ = time_;
  growth_rate_ = gamma;
  // Grid for the final diameter, so it stays valid while the spheres grow.
  rebuild(sigma_final);

  const std::uint64_t block =
      params.rescale_every_collisions > 0 ? params.rescale_every_collisions : size();
  const auto budget =
      static_cast<std::uint64_t>(params.max_collisions_per_particle * static_cast<double>(size()));
  while (true) {
    const std::uint64_t done = process(t_end, block);
    if (done < block) break;  // reached t_end
    if (total_collisions_ - collisions_before > budget) {
      const double phi_now = packing_fraction();
      throw Error(fmt::format("compression stalled at packing fraction {:.4f} (target {}) after "
                              "{} collisions, the budget of {:.4g} per sphere: jammed?",
                              phi_now, target, total_collisions_ - collisions_before,
                              params.max_collisions_per_particle),
                  kWhere, "choose a lower target or a slower diameter_growth_rate");
    }
    // Growth heats the fluid; rescaling keeps the growth slow compared with thermal motion.
    synchronise();
    double total_mass = 0.0;
    for (const double m : mass_) total_mass += m;
    const Vec3 drift = momentum() / total_mass;
    for (auto& f : flight_) f.v -= drift;
    const double factor = std::sqrt(params.kT / temperature());
    for (auto& f : flight_) f.v *= factor;
    predict_all();
    if (params.progress) params.progress((time_ - t_start) / (t_end - t_start));
  }
  time_ = t_end;
  synchronise();
  // Fix the radii at exactly the target packing fraction (the growth law reaches it only to
  // round-off in t_end) and stop growing.
  for (std::size_t i = 0; i < size(); ++i) {
    flight_[i].radius_start = flight_[i].radius_start * scale;
  }
  growth_start_ = time_;
  growth_rate_ = 0.0;
  const std::uint64_t collisions_done = total_collisions_ - collisions_before;
  rebuild(largest_diameter());
  check_no_overlaps();
  rescale_velocities(params.kT);
  return {packing_fraction(), t_end - t_start, collisions_done};
}

double HardSphereMD::packing_fraction() const {
  double volume = 0.0;
  for (std::size_t i = 0; i < size(); ++i) volume += std::pow(radius_at(i, time_), 3);
  return (4.0 / 3.0) * std::numbers::pi * volume / box_.volume();
}

std::vector<Vec3> HardSphereMD::unwrapped_positions() const {
  std::vector<Vec3> out(size());
  for (std::size_t k = 0; k < size(); ++k)
    out[order_[k]] = box_.unwrap(position_at(k, time_), image_[k]);
  return out;
}

void HardSphereMD::write_to(System& system) const {
  ParticleData& p = system.particles;
  if (p.n_local() != size())
    throw Error(fmt::format("the System holds {} particles, the engine {}", p.n_local(), size()),
                kWhere, "write back into the System the engine was built from");
  p.clear_ghosts();
  for (std::size_t k = 0; k < size(); ++k) {
    const std::size_t i = order_[k];
    if (p.tag[i] != tag_[k])
      throw Error(fmt::format("particle {} has tag {} in the System but {} in the engine", i,
                              p.tag[i], tag_[k]),
                  kWhere, "do not reorder the System while the engine runs");
    Vec3 x = position_at(k, time_);
    Image image = image_[k];
    box_.wrap(x, image);
    p.x[i] = x;
    p.image[i] = image;
    p.v[i] = flight_[k].v;
    p.radius[i] = radius_at(k, time_);
  }
  system.box = box_;
  system.time = time_;
}

void HardSphereMD::check_no_overlaps() const {
  const Vec3 lengths = box_.lengths();
  for (std::uint32_t i = 0; i < size(); ++i) {
    const Vec3 xi = position_at(i, time_);
    for_each_neighbor(i, [&](std::uint32_t j, const CellCoord& shift) {
      if (j <= i) return;
      const double distance = norm(xi - (position_at(j, time_) + scaled_shift(shift, lengths)));
      const double sigma = radius_at(i, time_) + radius_at(j, time_);
      if (distance < (1.0 - options_.overlap_tolerance) * sigma)
        throw Error(fmt::format("spheres with tags {} and {} overlap: distance {:.12g} < "
                                "sum of radii {:.12g} (relative overlap {:.3e})",
                                tag_[i], tag_[j], distance, sigma, 1.0 - distance / sigma),
                    fmt::format("{} at time {}", kWhere, time_),
                    "hard spheres may touch but never overlap; move them apart");
    });
  }
}

double HardSphereMD::kinetic_energy() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < size(); ++i) sum += mass_[i] * norm2(flight_[i].v);
  return 0.5 * sum;
}

Vec3 HardSphereMD::momentum() const {
  Vec3 sum{};
  for (std::size_t i = 0; i < size(); ++i) sum += mass_[i] * flight_[i].v;
  return sum;
}

double HardSphereMD::temperature() const {
  const double dof = 3.0 * static_cast<double>(size()) - 3.0;
  return dof > 0.0 ? 2.0 * kinetic_energy() / dof : 0.0;
}

double HardSphereMD::collision_rate() const {
  const double t = observation_time();
  if (!(t > 0.0)) throw Error("no observation time yet: run before asking for rates", kWhere);
  return 2.0 * static_cast<double>(collisions_) / (static_cast<double>(size()) * t);
}

// ---- checkpoints ----

namespace {

constexpr const char* kStateTag = "HardSphereMD/2";  // 2: with the cell order
using engine_state::kResumeHint;

}  // namespace

void HardSphereMD::save_state(ByteWriter& out) const {
  save_preamble(out, kStateTag);
  out.put<std::int32_t>(options_.max_cells_per_axis);
  out.put(options_.queue_events_per_particle);
  out.put(time_);
  for (const Flight& f : flight_) {  // field by field: the padding of Flight is not state
    out.put(f.x);
    out.put(f.t_last);
    out.put(f.v);
    out.put(f.radius_start);
  }
  out.put_vector(image_);
  out.put_vector(mass_);
  out.put_vector(tag_);
  out.put_vector(order_);
  save_counters(out);
  out.put(growth_start_);
  out.put(growth_rate_);
  save_calendar(out);
  out.put<std::uint64_t>(compact_above_);
  save_statistics(out, {});
}

void HardSphereMD::load_state(ByteReader& in) {
  check_preamble(in, kStateTag, "hard-sphere", "spheres");
  const auto max_cells = in.get<std::int32_t>();
  const auto events_per_particle = in.get<double>();
  if (max_cells != options_.max_cells_per_axis ||
      events_per_particle != options_.queue_events_per_particle)
    throw Error(fmt::format("the checkpoint was written with max_cells_per_axis = {} and "
                            "queue_events_per_particle = {}, this engine has {} and {}",
                            max_cells, events_per_particle, options_.max_cells_per_axis,
                            options_.queue_events_per_particle),
                "checkpoint", "resume with the engine options that wrote the checkpoint");
  CoreCheckpoint core;
  core.time = in.get<double>();
  std::vector<Flight> flight(size());
  for (Flight& f : flight) {
    f.x = in.get<Vec3>();
    f.t_last = in.get<double>();
    f.v = in.get<Vec3>();
    f.radius_start = in.get<double>();
  }
  core.image = in.get_vector<Image>();
  auto mass = in.get_vector<double>();
  auto tag = in.get_vector<std::int64_t>();
  auto order = in.get_vector<std::uint32_t>();
  load_counters(in, core);
  if (core.image.size() != size() || mass.size() != size() || tag.size() != size() ||
      order.size() != size() || core.counter.size() != size() ||
      core.next_crossing.size() != size())
    throw Error("the checkpoint's per-sphere lists have the wrong length", "checkpoint",
                "the checkpoint is corrupt or from another version");
  // The checkpoint's cell order may differ from this engine's: compare sphere by System index.
  std::vector<std::uint32_t> rank(size(), std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t k = 0; k < size(); ++k) {
    if (order[k] >= size() || rank[order[k]] != std::numeric_limits<std::uint32_t>::max())
      throw Error("the checkpoint's sphere order is not a permutation", "checkpoint",
                  "the checkpoint is corrupt or from another version");
    rank[order[k]] = k;
  }
  for (std::size_t k = 0; k < size(); ++k) {
    const std::uint32_t i = order[k], mine = rank_[i];
    if (tag[k] != tag_[mine])
      throw Error(fmt::format("sphere {} has tag {} in the checkpoint but {} in the input", i,
                              tag[k], tag_[mine]),
                  "checkpoint", kResumeHint);
    if (mass[k] != mass_[mine])
      throw Error(fmt::format("sphere {} (tag {}) has mass {:.17g} in the checkpoint but {:.17g} "
                              "in the input",
                              i, tag[k], mass[k], mass_[mine]),
                  "checkpoint", kResumeHint);
  }
  const double growth_start = in.get<double>();
  const double growth_rate = in.get<double>();
  load_calendar(in, core);
  const auto compact_above = in.get<std::uint64_t>();
  load_statistics(in, core, {});

  commit(std::move(core));
  flight_ = std::move(flight);
  mass_ = std::move(mass);
  tag_ = std::move(tag);
  order_ = std::move(order);
  rank_ = std::move(rank);
  growth_start_ = growth_start;
  growth_rate_ = growth_rate;
  compact_above_ = static_cast<std::size_t>(compact_above);
  check_no_overlaps();
}

// The shared event loop, compiled here with the collisions and predictions it inlines.
template class EventEngineCore<HardSphereMD>;

}  // namespace mesopart
