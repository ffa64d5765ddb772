// `mesopart run FILE [--resume CKPT] [--steps N] [--threads N] [--output-dir DIR] [--quiet]`
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/atomic_file.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/observers/dpd_temperature_check.hpp"
#include "mesopart/simulation/observers/writers.hpp"
#include "progress.hpp"
#include "stop_signals.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart::cli {

namespace {
struct RunOptions {
  std::string input;
  std::string resume;
  std::string output_dir;
  std::int64_t steps = -1;
  int threads = -1;
  bool quiet = false;
};
/// The checkpoint a run stopped by SIGINT/SIGTERM writes when the input names none.
constexpr const char* kInterruptedCheckpoint = "interrupted.ckpt";

/// Removes the temp files that processes killed while rewriting `targets` left (see
/// remove_stale_temp_files), saying so: done at the start, before this run writes anything.
void clean_stale_temp_files(const std::vector<std::string>& targets) {
  for (const std::string& target : targets) {
    if (target.empty()) continue;
    for (const StaleTempFile& f : mesopart::remove_stale_temp_files(target))
      fmt::print(stderr, "mesopart: removed '{}', a temp file left by process {}, which is gone\n",
                 f.path, f.pid);
  }
}

/// The last lines of a run stopped by a signal; returns the documented exit status.
int report_stop(int signal, const std::string& where, const std::string& checkpoint) {
  if (checkpoint.empty()) {
    fmt::print(stderr, "mesopart: stopped by {} at {}; outputs flushed (no checkpoint path)\n",
               stop_signal_name(signal), where);
  } else {
    fmt::print(stderr,
               "mesopart: stopped by {} at {}; outputs flushed, checkpoint '{}'; continue with "
               "--resume '{}'\n",
               stop_signal_name(signal), where, checkpoint, checkpoint);
  }
  return stopped_exit_status(signal);
}

/// An input with [event_driven]: exact hard-body MD on a time schedule (no steps).
/// --steps limits the number of thermo samples; --resume continues from a checkpoint that
/// [event_driven.checkpoint] wrote.
int run_event_driven(const RunOptions& opt) {
  BuildOptions build;
  build.resume = !opt.resume.empty();
  build.output_directory = opt.output_dir;
  EventDrivenConfig config = build_event_driven_from_toml_file(opt.input, build);
  EventDrivenSimulation& sim = *config.simulation;
  // A stop writes its checkpoint where the schedule's go, or (none planned) to
  // interrupted.ckpt: a path alone, with no `every` and no final one, writes only that.
  if (config.schedule.checkpoint_path.empty())
    config.schedule.checkpoint_path =
        (std::filesystem::path(config.output_directory) / kInterruptedCheckpoint).string();
  clean_stale_temp_files({config.schedule.checkpoint_path, config.schedule.rdf_path,
                           config.schedule.msd_path, config.schedule.msd_fit_path});
  if (opt.steps >= 0)
    config.schedule.duration = std::min(
        config.schedule.duration, static_cast<double>(opt.steps) * config.schedule.sample_every);
  const std::uint64_t samples = EventDrivenSimulation::sample_count(config.schedule);
  std::uint64_t first_sample = 0;
  if (build.resume) {
    sim.load_checkpoint(opt.resume);
    first_sample = *sim.resumed_sample();
    fmt::print(stderr, "mesopart: resumed from '{}' at t = {:.6g} (sample {})\n", opt.resume,
               sim.time(), first_sample);
    for (const std::string& note : sim.resume_notes())
      fmt::print(stderr, "mesopart: resume: {}\n", note);
    if (first_sample > samples)
      throw Error(fmt::format("the checkpoint is at sample {}, past the end of the run ({} "
                              "samples)",
                              first_sample, samples),
                  opt.resume, "raise [event_driven] time or --steps");
  }
  fmt::print(stderr,
             "mesopart {}: event-driven hard {}s, {} bodies, box {:.6g} x {:.6g} x {:.6g}\n",
             MESOPART_VERSION, config.shape, sim.size(), sim.box().length(0), sim.box().length(1),
             sim.box().length(2));
  for (const std::string& warning : config.warnings)
    fmt::print(stderr, "mesopart: warning: {}\n", warning);
  // Collisions before this invocation (a resumed run's checkpoint), left out of the rate.
  const std::uint64_t collisions_before =
      sim.has_cubes() ? sim.cubes()->total_collisions() : sim.spheres()->total_collisions();
  const auto t0 = std::chrono::steady_clock::now();
  // From here a signal stops the run cleanly at its next sample (a compression ends first).
  install_stop_signals();
  // A resumed run continues the compressed, equilibrated state of its checkpoint.
  if (config.compression && !build.resume) {
    CompressionParams params = *config.compression;
    Progress growth = Progress::phase(
        fmt::format("compressing to packing fraction {:.6g}", params.target_packing_fraction),
        opt.quiet);
    params.progress = [&](double fraction) { growth.update_fraction(fraction); };
    const CompressionResult c = sim.compress(params);
    growth.update_fraction(1.0);
    growth.finish();
    fmt::print(stderr,
               "mesopart: compressed to packing fraction {:.6g} in {} collisions (t = {:.4g})\n",
               c.packing_fraction, c.collisions, c.duration);
  }
  std::uint64_t total_collisions = 0;
  sim.set_stop_check([] { return stop_signal() != 0; });
  Progress progress(samples - first_sample, first_sample, 1, opt.quiet);
  // A resumed run does not equilibrate again.
  std::optional<Progress> equilibration;
  if (config.schedule.equilibrate > 0 && !build.resume)
    equilibration = Progress::phase(
        fmt::format("equilibrating for t = {:.6g}", config.schedule.equilibrate), opt.quiet);
  const EventDrivenSample last = sim.run(
      config.schedule,
      [&](std::uint64_t done, std::uint64_t) {
        if (equilibration) {
          equilibration->finish();
          equilibration.reset();
        }
        progress.update(done - first_sample, 0.0);
      },
      [&](double fraction) {
        if (equilibration) equilibration->update_fraction(fraction);
      });
  progress.finish();
  if (const auto at = sim.stopped_at())
    return report_stop(stop_signal(), fmt::format("sample {} (t = {:.6g})", *at, sim.time()),
                       sim.checkpoints_written().empty() ? std::string()
                                                         : sim.checkpoints_written().back());
  if (config.schedule.checkpoint_final && !sim.checkpoints_written().empty())
    fmt::print(stderr, "mesopart: checkpoint '{}'\n", sim.checkpoints_written().back());
  total_collisions =
      sim.has_cubes() ? sim.cubes()->total_collisions() : sim.spheres()->total_collisions();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print(stderr,
             "mesopart: t = {:.6g}, {} collisions in {:.3g} s ({:.4g} per second); last sample: "
             "T = {:.6g}, Z = {:.6g}, packing fraction {:.6g}\n",
             sim.time(), total_collisions - collisions_before, wall,
             wall > 0 ? static_cast<double>(total_collisions - collisions_before) / wall : 0.0,
             last.temperature, last.compressibility_factor, last.packing_fraction);
  if (const auto& d = sim.diffusion())
    fmt::print(stderr, "mesopart: D = {:.6g} +- {:.2g} (MSD fit over t = {} to {})\n", d->diffusion,
               d->diffusion_error, d->t_min, d->t_max);
  return 0;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run the simulation described by a TOML input file");
  sub->add_option("input", opt->input, "Input file (TOML); see docs/input-reference.md")
      ->required();
  sub->add_option("--resume", opt->resume,
                  "Continue bit-for-bit from this checkpoint (written by the same input) up to "
                  "[run] steps in total ([event_driven]: to the end of its time)");
  sub->add_option("--steps", opt->steps,
                  "Stop after this step (overrides [run] steps; [event_driven]: this sample)");
  sub->add_option("--threads", opt->threads, "OpenMP threads (overrides [run] threads)");
  sub->add_option("--output-dir", opt->output_dir, "Directory for outputs (overrides [output])");
  sub->add_flag("--quiet,-q", opt->quiet, "No progress line");

  return [opt]() -> int {
    if (is_event_driven_input(opt->input)) return run_event_driven(*opt);
    BuildOptions build;
    build.resume = !opt->resume.empty();
    build.output_directory = opt->output_dir;
    RunConfig config = build_from_toml_file(opt->input, build);
    Simulation& sim = *config.simulation;
    const std::string failure_path =
        (std::filesystem::path(config.output_directory) / "failed.ckpt").string();
    // A stop writes its checkpoint where the input's go, or (none configured) here.
    const std::string stop_pattern =
        config.checkpoint.enabled
            ? config.checkpoint.path
            : (std::filesystem::path(config.output_directory) / kInterruptedCheckpoint).string();
    {
      std::vector<std::string> targets{failure_path, stop_pattern};
      for (const auto& observer : sim.observers())
        for (const std::string& path : observer->replaced_files()) targets.push_back(path);
      clean_stale_temp_files(targets);
    }
    const int threads = opt->threads >= 0 ? opt->threads : config.threads;
#ifdef MESOPART_HAVE_OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    const int used_threads = omp_get_max_threads();
#else
    const int used_threads = 1;
    (void)threads;
#endif
    const std::uint64_t total =
        opt->steps >= 0 ? static_cast<std::uint64_t>(opt->steps) : config.steps;
    if (build.resume) {
      try {
        sim.load_state(read_checkpoint(opt->resume));
      } catch (const Error& e) {
        // Name the checkpoint file, not the generic "checkpoint", in the message.
        throw Error(e.message(), e.where() == "checkpoint" ? opt->resume : e.where(), e.hint());
      }
      fmt::print(stderr, "mesopart: resumed from '{}' at step {}\n", opt->resume,
                 sim.system().step);
      for (const std::string& note : sim.resume_notes())
        fmt::print(stderr, "mesopart: resume: {}\n", note);
      if (sim.system().step > total)
        throw Error(fmt::format("the checkpoint is at step {}, past the end of the run ({})",
                                sim.system().step, total),
                    opt->resume, "raise [run] steps or --steps");
    }
    const System& sys = sim.system();
    fmt::print(stderr,
               "mesopart {}: {} particles, box {:.6g} x {:.6g} x {:.6g}, dt {}, {} "
               "thread(s)\n",
               MESOPART_VERSION, sys.particles.n_local(), sys.box.length(0), sys.box.length(1),
               sys.box.length(2), sys.dt, used_threads);
    // From here a signal stops the run cleanly after its next step (a minimisation ends first).
    install_stop_signals();
    if (config.minimize.enabled && !build.resume) {
      const MinimizeReport report = minimize_before_run(config);
      fmt::print(stderr, "mesopart: {}\n", report.summary);
    }
    // A run that fails writes a last checkpoint beside the others so nothing is lost.
    sim.set_failure_handler([failure_path](const Simulation& s) {
      try {
        CheckpointWriter::write(s, failure_path);
        fmt::print(stderr, "mesopart: wrote the last state to '{}'\n", failure_path);
      } catch (const Error& e) {
        fmt::print(stderr, "mesopart: could not write the last state: {}\n", e.what());
      }
    });
    // Set up now (a no-op if minimisation did): its checks stop bad physics before any output,
    // and its notes (e.g. the granular contact time) belong at the head of the log.
    if (!sim.is_set_up()) sim.setup();
    for (const std::string& note : sim.setup_notes()) fmt::print(stderr, "mesopart: {}\n", note);
    const std::uint64_t start_step = sys.step;
    const std::uint64_t steps = total - start_step;
    // A resumed run observes the steps after its checkpoint's; a new one step 0 too.
    for (const std::string& warning :
         never_recorded_warnings(config, build.resume ? start_step + 1 : start_step, total))
      fmt::print(stderr, "mesopart: warning: {}\n", warning);
    Progress progress(steps, start_step, config.progress_every, opt->quiet);
    sim.set_progress([&](std::uint64_t done, std::uint64_t) {
      progress.update(done, sim.particle_steps_per_second());
    });
    sim.set_stop_check([] { return stop_signal() != 0; });
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t done = sim.run(steps, !build.resume);
    progress.finish();
    if (done < steps) {
      // Stopped by a signal: the observers have flushed (and rewritten the analyses) as at
      // the end; a checkpoint of this step makes the outputs resumable from here.
      const std::string path = CheckpointWriter(stop_pattern, 0).path_for(sys.step);
      CheckpointWriter::write(sim, path);
      return report_stop(stop_signal(), fmt::format("step {}", sys.step), path);
    }
    for (const auto& observer : sim.observers())
      if (const auto* check = dynamic_cast<const DpdTemperatureCheck*>(observer.get()))
        for (const std::string& warning : check->warnings())
          fmt::print(stderr, "mesopart: warning: {}\n", warning);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (config.checkpoint.enabled && config.checkpoint.write_final) {
      CheckpointWriter writer(config.checkpoint.path, 0);
      const std::string path = writer.path_for(sys.step);
      CheckpointWriter::write(sim, path);
      fmt::print(stderr, "mesopart: checkpoint '{}'\n", path);
    }
    sim.compute_forces({true, true});  // energy and virial of the final state for the summary
    const ThermoSample t = sim.thermo();
    fmt::print(stderr,
               "mesopart: {} steps in {:.3g} s: {:.4g} particle-steps/s; final T = {:.6g}, "
               "P = {:.6g}\n",
               steps, wall,
               wall > 0 ? static_cast<double>(steps) * sys.particles.n_local() / wall : 0.0,
               t.temperature, t.pressure);
    return 0;
  };
}

}  // namespace mesopart::cli
