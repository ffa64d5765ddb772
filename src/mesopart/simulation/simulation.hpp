// Simulation: owns the System, the force evaluator (which owns the interactions, the
// neighbour list and the Comm: simulation/force_evaluator.hpp), the integrator and the
// observers, and runs the step loop. The TOML reader builds one through this public API,
// exactly as tests do.
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mesopart/integrators/integrator.hpp"
#include "mesopart/io/checkpoint_fingerprint.hpp"
#include "mesopart/interactions/interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

/// Thermodynamic state of the current step.
struct ThermoSample {
  std::uint64_t step = 0;
  double time = 0.0;
  double temperature = 0.0;
  double kinetic_energy = 0.0;
  double potential_energy = 0.0;
  double total_energy = 0.0;
  double pressure = 0.0;
  Mat3 pressure_tensor;
  double number_density = 0.0;
  double particle_steps_per_second = 0.0;
  // With rigid bodies the units are bodies and free particles: kinetic energy, temperature
  // and pressure are those of their centres of mass and rotations (the molecular pressure), and
  // the two temperatures below are reported apart (equal in equilibrium).
  double translational_temperature = 0.0;
  double rotational_temperature = 0.0;
};

class Simulation {
 public:
  explicit Simulation(System system);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  System& system() { return system_; }
  const System& system() const { return system_; }

  void add_interaction(std::unique_ptr<Interaction> interaction);
  void set_integrator(std::unique_ptr<Integrator> integrator);
  void add_observer(std::unique_ptr<Observer> observer);
  const std::vector<std::unique_ptr<Interaction>>& interactions() const {
    return forces_.interactions();
  }
  const std::vector<std::unique_ptr<Observer>>& observers() const { return observers_; }
  Integrator* integrator() { return integrator_.get(); }

  NeighborList& neighbor_list() { return forces_.list(); }
  const NeighborList& neighbor_list() const { return forces_.list(); }
  /// The force evaluation (interactions, list, Comm) this Simulation steps with.
  const ForceEvaluator& force_evaluator() const { return forces_; }
  /// Reorder particles spatially every this many neighbour builds (0 = never; 20 by default).
  void set_sort_every(std::uint64_t builds) { forces_.set_sort_every(builds); }
  /// Spheres of different rigid bodies closer than this fraction of their radii sum at set-up
  /// are an overlapping start, refused.
  static constexpr double kBodyOverlapFraction = 0.8;
  /// Stop if one step would move a particle (from rest, by its force) more than this
  /// fraction of the skin: catches exploding overlaps before they happen.
  void set_max_kick_fraction(double f) { max_kick_fraction_ = f; }
  double max_kick_fraction() const { return max_kick_fraction_; }

  /// Checks the set-up, builds ghosts and neighbour list, evaluates forces. Idempotent.
  void setup();
  /// Lines the interactions' set-up checks left for the log (e.g. the granular contact
  /// time), from the last setup().
  const std::vector<std::string>& setup_notes() const { return setup_notes_; }
  /// setup() has run since the last change of interactions.
  bool is_set_up() const { return ready_; }
  /// Runs `steps` steps, calling due observers after each step (and at the start step
  /// unless `observe_start` is false, as on a resume). Returns the steps done: fewer when the
  /// stop check asked to stop.
  std::uint64_t run(std::uint64_t steps, bool observe_start = true);
  /// Polled after every step (after its observers): when it returns true, run() ends there as
  /// at its last step (observers finish). The CLI's SIGINT/SIGTERM handler feeds it.
  void set_stop_check(std::function<bool()> check) { stop_check_ = std::move(check); }
  /// Called when a run stops on an error, before the error propagates (the CLI writes a
  /// last checkpoint here).
  void set_failure_handler(std::function<void(const Simulation&)> handler) {
    on_failure_ = std::move(handler);
  }
  /// Called after each step with (steps done in this run, steps requested).
  void set_progress(std::function<void(std::uint64_t, std::uint64_t)> progress) {
    progress_ = std::move(progress);
  }

  /// Rebuilds ghosts/list if needed and evaluates all forces of the current positions
  /// (ForceEvaluator::evaluate), keeping the tally for thermo().
  ForceTally compute_forces(const ForceFlags& flags);
  /// Thermodynamic sample of the current step (energy/virial from the last evaluation).
  ThermoSample thermo() const;
  /// The last force evaluation's energy/virial and which of them are valid.
  const ForceTally& last_tally() const { return tally_; }
  const ForceFlags& last_flags() const { return tally_flags_; }
  double particle_steps_per_second() const { return rate_; }

  /// What identifies the input this Simulation was built from (the TOML reader sets it);
  /// save_state records it and load_state refuses a checkpoint whose fingerprint differs in
  /// structure (see checkpoint_fingerprint.hpp). Empty by default: nothing is compared.
  void set_fingerprint(InputFingerprint fingerprint) { fingerprint_ = std::move(fingerprint); }
  const InputFingerprint& fingerprint() const { return fingerprint_; }

  /// Full state for a checkpoint: the fingerprint, then the state only (system clock,
  /// particles, bodies, box; integrator, interaction, list and observer state), then the
  /// lengths of the observers' output files, which it first puts on the disk (the only thing
  /// it changes, and no simulation state: simulation/output_lengths). Structure (species,
  /// parameters) is not restored from it: the input rebuilds it.
  std::vector<unsigned char> save_state() const;
  /// Restores a state written by save_state into this Simulation, which must have been built
  /// from the same structure: throws Error naming each structural difference otherwise. dt
  /// and stateless outputs are the input's; resume_notes() says which values differ. The
  /// output files are cut back to their lengths at the checkpoint before the next write.
  void load_state(const std::vector<unsigned char>& bytes);
  /// Run-control values the last load_state took from the input although the checkpoint had
  /// others ("integrator.dt = 0.01 from the input (checkpoint had 0.04)").
  const std::vector<std::string>& resume_notes() const { return resume_notes_; }

 private:
  void check_setup() const;
  void check_kicks() const;
  ForceFlags flags_for_step(std::uint64_t step) const;

  System system_;
  ForceEvaluator forces_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<std::unique_ptr<Observer>> observers_;
  double max_kick_fraction_ = 0.5;
  bool ready_ = false;
  std::vector<std::string> setup_notes_;
  InputFingerprint fingerprint_;
  std::vector<std::string> resume_notes_;
  bool resumed_ = false;  ///< load_state ran: rebuild the list from its saved reference
  ForceTally tally_;
  ForceFlags tally_flags_;
  double rate_ = 0.0;
  std::function<void(const Simulation&)> on_failure_;
  std::function<void(std::uint64_t, std::uint64_t)> progress_;
  std::function<bool()> stop_check_;
};

}  // namespace mesopart
