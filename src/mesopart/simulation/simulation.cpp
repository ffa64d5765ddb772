#include "mesopart/simulation/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/system_state.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/simulation/output_lengths.hpp"

namespace mesopart {

Simulation::Simulation(System system) : system_(std::move(system)) {
  forces_.set_sort_every(20);
}

void Simulation::add_interaction(std::unique_ptr<Interaction> interaction) {
  forces_.add_interaction(std::move(interaction));
  ready_ = false;
}

void Simulation::set_integrator(std::unique_ptr<Integrator> integrator) {
  integrator_ = std::move(integrator);
}

void Simulation::add_observer(std::unique_ptr<Observer> observer) {
  observers_.push_back(std::move(observer));
}

void Simulation::check_setup() const {
  const ParticleData& p = system_.particles;
  if (!integrator_) throw Error("no integrator is set", "simulation");
  if (!system_.bodies.empty()) {
    if (!integrator_->moves_bodies())
      throw Error(fmt::format("the system has {} rigid bodies, but integrator '{}' moves only "
                              "free particles",
                              system_.bodies.size(), integrator_->name()),
                  "integrator.style", "use style = \"rigid_nve\" or \"rigid_berendsen\"");
    check_bodies(system_);
  }
  if (p.n_local() == 0) throw Error("the system has no particles", "particles");
  if (!(system_.dt > 0) || !std::isfinite(system_.dt))
    throw Error(fmt::format("time step dt = {} must be > 0", system_.dt), "run.dt");
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (!(p.mass[i] > 0))
      throw Error(
          fmt::format("particle tag {} has mass {}: masses must be > 0", p.tag[i], p.mass[i]),
          "particles");
    if (!(p.radius[i] >= 0))
      throw Error(
          fmt::format("particle tag {} has radius {}: radii must be >= 0", p.tag[i], p.radius[i]),
          "particles");
    if (p.species[i] < 0 || p.species[i] >= std::max(1, system_.species.size()))
      throw Error(
          fmt::format("particle tag {} has unknown species index {}", p.tag[i], p.species[i]),
          "particles");
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(p.x[i][d]) || !std::isfinite(p.v[i][d]))
        throw Error(fmt::format("particle tag {} has a non-finite position or velocity", p.tag[i]),
                    "particles");
      if (!system_.box.periodic(d) &&
          (p.x[i][d] < system_.box.lo()[d] || p.x[i][d] >= system_.box.hi()[d]))
        throw Error(
            fmt::format("particle tag {} at {} = {} lies outside the bounded box "
                        "[{}, {})",
                        p.tag[i], "xyz"[d], p.x[i][d], system_.box.lo()[d], system_.box.hi()[d]),
            "particles", "move it inside, enlarge the box or make the axis periodic");
    }
  }
}

void Simulation::setup() {
  check_setup();
  forces_.configure(system_);
  if (resumed_ && forces_.has_reference_for(system_)) {
    forces_.rebuild_at_reference(system_);
  } else {
    if (forces_.list().builds() > 0) forces_.check_displacements(system_);
    forces_.rebuild(system_);
  }
  if (!system_.bodies.empty()) refresh_member_indices(system_);
  // Overlapping bodies are refused at the start of a run, not on a resume: soft interactions
  // (a DPD solvent) let spheres approach closer during the dynamics, and that is no error.
  if (!system_.bodies.empty() && !resumed_) {
    if (const auto overlap = find_body_overlap(system_, forces_.list(), kBodyOverlapFraction)) {
      const ParticleData& p = system_.particles;
      auto owner = [&](std::size_t i) {
        return p.body[i] >= 0 ? fmt::format("body {}", p.body[i]) : std::string("free particle");
      };
      throw Error(fmt::format("{} and {} overlap at the start: their spheres tag {} and tag {} "
                              "are {:.4g} apart, less than {} of the sum of their radii ({:.4g})",
                              owner(overlap->i), owner(overlap->j), p.tag[overlap->i],
                              p.tag[overlap->j], overlap->distance, kBodyOverlapFraction,
                              p.radius[overlap->i] + p.radius[overlap->j]),
                  fmt::format("step {}", system_.step),
                  "place the bodies farther apart (a larger lattice spacing or a lower packing "
                  "fraction) and compress them during the run");
    }
  }
  setup_notes_.clear();
  for (const auto& inter : forces_.interactions()) inter->check_setup(system_, setup_notes_);
  ready_ = true;
  if (resumed_) {
    // Keep the forces saved in the checkpoint: velocity-dependent forces (DPD) were evaluated
    // with the integrator's predicted velocities, which a fresh evaluation could not repeat.
    resumed_ = false;
    return;
  }
  // Not a step: contact histories are read, not advanced (LAMMPS's setup does the same).
  ForceFlags flags = flags_for_step(system_.step);
  flags.advance_history = false;
  compute_forces(flags);
  check_kicks();
}

void Simulation::check_kicks() const {
  // A particle whose force alone would carry it past half the skin in one step means an
  // overlap the integrator cannot resolve: stop before it explodes and name the pair.
  const ParticleData& p = system_.particles;
  const NeighborList& list = forces_.list();
  const double dt2 = system_.dt * system_.dt;
  const double limit = max_kick_fraction_ * list.skin();
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const double kick = norm(p.f[i]) * dt2 / (2.0 * p.mass[i]);
    if (kick <= limit) continue;
    // Find the closest listed partner (either side of a half-list pair, ghosts included).
    std::size_t nearest = i;
    double best = HUGE_VAL;
    const std::size_t nl = p.n_local();
    auto source = [&](std::size_t k) { return k < nl ? k : p.ghost_source[k - nl]; };
    for (std::size_t a = 0; a < list.rows(); ++a)
      for (const std::uint32_t b : list.neighbors(a)) {
        const bool a_is_i = a == i, b_is_i = source(b) == i;
        if (!a_is_i && !b_is_i) continue;
        const double r2 = norm2(p.x[b] - p.x[a]);
        if (r2 < best) {
          best = r2;
          nearest = a_is_i ? source(b) : a;
        }
      }
    // DPD beads overlap by design (soft repulsion), so a kick that large is a time step too
    // large for the conservative force or the thermostat's random force, not an overlap.
    if (const std::vector<DpdThermostat*> dpd = dpd_thermostats(forces_.interactions());
        !dpd.empty()) {
      double a_max = 0.0, gamma_max = 0.0;
      for (const DpdThermostat* t : dpd)
        for (int a = 0; a < t->params().n_species(); ++a)
          for (int b = 0; b < t->params().n_species(); ++b) {
            a_max = std::max(a_max, t->params()(a, b).a);
            gamma_max = std::max(gamma_max, t->params()(a, b).gamma);
          }
      // Groot & Warren (1997): dt = 0.04-0.06 at a = 25, rho = 3, gamma = 4.5 (m = kT = 1);
      // the stable dt falls as 1/sqrt(a) for a stiffer repulsion (its frequency) and as 1/gamma
      // for a stronger friction (gamma dt / m must stay small).
      const double a_ref = std::max(a_max > 0 ? a_max : 25.0, 25.0);
      double dt_safe = 0.04 * std::sqrt(25.0 / a_ref);
      if (gamma_max > 0) dt_safe = std::min(dt_safe, 0.2 * p.mass[i] / gamma_max);
      throw Error(
          fmt::format("dt = {} is too large for DPD: the conservative and random forces on "
                      "particle tag {} ({:.4g}) would move it {:.4g} in one step, more than {} of "
                      "the skin {}",
                      system_.dt, p.tag[i], norm(p.f[i]), kick, max_kick_fraction_, list.skin()),
          fmt::format("step {}", system_.step),
          fmt::format("use dt <= {:.3g} (Groot & Warren: dt <= 0.04-0.06 for a = 25, rho = 3; "
                      "here {}, gamma = {:.4g}); [minimize] does not help: DPD beads overlap "
                      "by design",
                      dt_safe,
                      a_max > 0 ? fmt::format("a = {:.4g}", a_max) : std::string("a taken as 25"),
                      gamma_max));
    }
    const std::string pair =
        nearest != i ? fmt::format("particles tag {} and tag {} overlap (distance {:.4g}); ",
                                   p.tag[i], p.tag[nearest], std::sqrt(best))
                     : fmt::format("particle tag {}: ", p.tag[i]);
    throw Error(fmt::format("{}force {:.4g} would move it {:.4g} in one step, more than {} of "
                            "the skin {}",
                            pair, norm(p.f[i]), kick, max_kick_fraction_, list.skin()),
                fmt::format("step {}", system_.step),
                "remove overlaps first with [minimize], or reduce dt");
  }
}

ForceFlags Simulation::flags_for_step(std::uint64_t step) const {
  ForceFlags flags = integrator_ ? integrator_->needs() : ForceFlags{};
  for (const auto& o : observers_)
    if (o->due(step)) {
      flags.energy = flags.energy || o->needs_energy();
      flags.virial = flags.virial || o->needs_virial();
      flags.contact_forces = flags.contact_forces || o->needs_contact_forces();
    }
  return flags;
}

ForceTally Simulation::compute_forces(const ForceFlags& flags) {
  const ForceTally tally = forces_.evaluate(system_, flags);
  tally_ = tally;
  tally_flags_ = flags;
  return tally;
}

std::uint64_t Simulation::run(std::uint64_t steps, bool observe_start) {
  using clock = std::chrono::steady_clock;
  // Set-up errors (bad configuration) propagate as they are: there is no run state to save.
  if (!ready_) setup();
  std::uint64_t done = steps;
  try {
    for (const auto& o : observers_) o->begin(*this);
    if (observe_start)
      for (const auto& o : observers_)
        if (o->due(system_.step)) o->observe(*this);
    const auto start = clock::now();
    const double n = static_cast<double>(system_.particles.n_local());
    for (std::uint64_t k = 1; k <= steps; ++k) {
      integrator_->pair_sweep(system_, forces_.list());
      integrator_->initial_integrate(system_);
      // The clock moves before the force evaluation: forces of step s are evaluated with
      // system.step == s, so step-keyed random forces (DPD) never repeat a step's numbers.
      ++system_.step;
      system_.time += system_.dt;
      const ForceTally tally = compute_forces(flags_for_step(system_.step));
      integrator_->final_integrate(system_, tally);
      const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
      rate_ = elapsed > 0 ? n * static_cast<double>(k) / elapsed : 0.0;
      for (const auto& o : observers_)
        if (o->due(system_.step)) o->observe(*this);
      if (progress_) progress_(k, steps);
      if (stop_check_ && k < steps && stop_check_()) {
        done = k;
        break;
      }
    }
    for (const auto& o : observers_) o->complete(*this);
    for (const auto& o : observers_) o->finish(*this);
  } catch (const Error&) {
    for (const auto& o : observers_) o->finish(*this);
    if (on_failure_) on_failure_(*this);
    throw;
  }
  return done;
}

ThermoSample Simulation::thermo() const {
  const ParticleData& p = system_.particles;
  ThermoSample s;
  s.step = system_.step;
  s.time = system_.time;
  const double volume = system_.box.volume();
  const bool bodies = !system_.bodies.empty();
  Mat3 pt;
  if (bodies) {
    const UnitKinetics k = unit_kinetics(system_);
    s.kinetic_energy = k.translational + k.rotational;
    s.temperature = k.temperature();
    s.translational_temperature = k.translational_temperature();
    s.rotational_temperature = k.rotational_temperature();
    pt = unit_kinetic_tensor(system_) + tally_.virial - member_virial(system_);
    s.number_density = static_cast<double>(unit_count(system_)) / volume;
  } else {
    s.kinetic_energy = kinetic_energy(p);
    s.temperature = temperature(p, system_.constrained_dof);
    s.translational_temperature = s.temperature;
    pt = kinetic_tensor(p) + tally_.virial;
    s.number_density = static_cast<double>(p.n_local()) / volume;
  }
  s.potential_energy = tally_.energy;
  s.total_energy = s.kinetic_energy + s.potential_energy;
  pt *= 1.0 / volume;
  s.pressure_tensor = pt;
  s.pressure = pt.trace() / 3.0;
  s.particle_steps_per_second = rate_;
  return s;
}

namespace {

/// An observer's saved state: empty for a stateless writer (thermo, trajectory), which may
/// come and go on a resume; the others (analyses, the substrate writer) must match.
std::vector<unsigned char> observer_state(const Observer& o) {
  ByteWriter w;
  o.save_state(w);
  return std::move(w.bytes());
}

std::string names_of(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s.empty() ? "none" : s;
}

}  // namespace

std::vector<unsigned char> Simulation::save_state() const {
  ByteWriter w;
  w.put(kSimulationStateMagic);
  fingerprint_.save(w);
  // Ghosts are not part of the state: save a ghost-free copy of the system.
  System copy = system_;
  copy.particles.clear_ghosts();
  save_system(w, copy);
  w.put_string(integrator_ ? integrator_->name() : "");
  if (integrator_) integrator_->save_state(w);
  w.put<std::uint64_t>(forces_.interactions().size());
  for (const auto& inter : forces_.interactions()) {
    w.put_string(inter->name());
    inter->save_state(w);
  }
  forces_.save_state(w);
  w.put<std::uint64_t>(observers_.size());
  for (const auto& o : observers_) {
    w.put_string(o->name());
    w.put_vector(observer_state(*o));
  }
  // Through the const observers_ the observers themselves are not const: syncing their files
  // changes what is on the disk, not the state saved above.
  save_output_lengths(w, observers_);
  return std::move(w.bytes());
}

void Simulation::load_state(const std::vector<unsigned char>& bytes) {
  constexpr const char* kSameInput = "resume with the same input file that wrote the checkpoint";
  ByteReader r(bytes);
  const auto magic = r.get<std::uint32_t>();
  if (magic == kEventDrivenStateMagic)
    throw Error(
        "the checkpoint was written by an event-driven run (an input with "
        "[event_driven]), not by this step-based input",
        "checkpoint", "resume it with the [event_driven] input that wrote it");
  if (magic != kSimulationStateMagic)
    throw Error("checkpoint holds an unknown simulation-state layout", "checkpoint");
  // Structure first: nothing is changed when the checkpoint belongs to another input.
  std::vector<std::string> notes =
      check_fingerprint(InputFingerprint::load(r), fingerprint_, "checkpoint");
  // dt is run control: the input's stays, and the run says so when it differs.
  const double saved_dt = load_system(r, system_);
  if (saved_dt != system_.dt)
    notes.push_back(
        fmt::format("dt = {} from the input (checkpoint had {})", system_.dt, saved_dt));
  const std::string integrator = r.get_string();
  if (!integrator_ || integrator != integrator_->name())
    throw Error(fmt::format("checkpoint was written with integrator '{}' but the input sets "
                            "'{}'",
                            integrator, integrator_ ? integrator_->name() : "none"),
                "checkpoint", kSameInput);
  integrator_->load_state(r);
  const auto n_inter = r.get<std::uint64_t>();
  if (n_inter != forces_.interactions().size())
    throw Error("checkpoint and input define different interactions", "checkpoint", kSameInput);
  for (const auto& inter : forces_.interactions()) {
    if (r.get_string() != inter->name())
      throw Error("checkpoint and input define different interactions", "checkpoint",
                  kSameInput);
    inter->load_state(r);
  }
  forces_.load_state(r);
  // Observers with state are matched in order; stateless writers are the input's to choose.
  std::vector<std::string> saved_names;
  std::vector<std::vector<unsigned char>> saved_states;
  const auto n_obs = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n_obs; ++k) {
    std::string name = r.get_string();
    std::vector<unsigned char> state = r.get_vector<unsigned char>();
    if (state.empty()) continue;
    saved_names.push_back(std::move(name));
    saved_states.push_back(std::move(state));
  }
  load_output_lengths(r, observers_, "checkpoint");
  if (!r.at_end()) throw Error("checkpoint has trailing data", "checkpoint");
  std::vector<Observer*> stateful;
  std::vector<std::string> input_names;
  for (const auto& o : observers_)
    if (!observer_state(*o).empty()) {
      stateful.push_back(o.get());
      input_names.push_back(o->name());
    }
  if (input_names != saved_names)
    throw Error(fmt::format("the checkpoint holds the state of the outputs/analyses {}, the "
                            "input makes {}",
                            names_of(saved_names), names_of(input_names)),
                "checkpoint",
                "keep the [analysis] tables (and [output.substrates]) of the input that wrote "
                "the checkpoint");
  for (std::size_t k = 0; k < stateful.size(); ++k) {
    ByteReader in(saved_states[k]);
    stateful[k]->load_state(in);
    if (!in.at_end())
      throw Error(fmt::format("the checkpoint's state of '{}' has trailing data", saved_names[k]),
                  "checkpoint", kSameInput);
  }
  resume_notes_ = std::move(notes);
  resumed_ = true;
  ready_ = false;
}

}  // namespace mesopart
