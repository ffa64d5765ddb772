#include "mesopart/simulation/event_driven_simulation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/atomic_file.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/output_file.hpp"

namespace mesopart {

namespace {
constexpr std::uint64_t kOverlapCheckEvery = 10;
}  // namespace

EventDrivenSimulation::EventDrivenSimulation(System system, HardSphereOptions options)
    : system_(std::move(system)), spheres_(std::make_unique<HardSphereMD>(system_, options)) {}

EventDrivenSimulation::EventDrivenSimulation(HardPolyhedronMD cubes, double edge)
    : cubes_(std::make_unique<HardPolyhedronMD>(std::move(cubes))), edge_(edge) {}

std::size_t EventDrivenSimulation::size() const {
  return cubes_ ? cubes_->size() : spheres_->size();
}
double EventDrivenSimulation::time() const {
  return cubes_ ? cubes_->time() : spheres_->time();
}
const Box& EventDrivenSimulation::box() const {
  return cubes_ ? cubes_->box() : spheres_->box();
}
double EventDrivenSimulation::packing_fraction() const {
  return cubes_ ? cubes_->packing_fraction() : spheres_->packing_fraction();
}

CompressionResult EventDrivenSimulation::compress(const CompressionParams& params) {
  if (cubes_)
    throw Error("compression by growth is implemented for hard spheres only", "event_driven",
                "start hard cubes at their packing fraction on the aligned lattice and melt them");
  return spheres_->compress(params);
}

void EventDrivenSimulation::run_until(double t) {
  if (cubes_)
    cubes_->run_until(t);
  else
    spheres_->run_until(t);
}

void EventDrivenSimulation::reset_statistics() {
  if (cubes_)
    cubes_->reset_statistics();
  else
    spheres_->reset_statistics();
}

EventDrivenSample EventDrivenSimulation::sample() const {
  EventDrivenSample s;
  s.time = time();
  s.packing_fraction = packing_fraction();
  const auto n = static_cast<double>(size());
  if (cubes_) {
    s.collisions = cubes_->collisions();
    s.temperature = cubes_->temperature();
    s.translational_temperature = cubes_->translational_temperature();
    s.rotational_temperature = cubes_->rotational_temperature();
    const double t_obs = cubes_->observation_time();
    if (t_obs > 0 && s.collisions > 0) {
      s.compressibility_factor = cubes_->compressibility_factor();
      s.pressure = cubes_->pressure();
      s.collision_rate = 2.0 * static_cast<double>(s.collisions) / (n * t_obs);
    }
    s.cubatic_order = cubatic_order(cubes_->orientations());
  } else {
    s.collisions = spheres_->collisions();
    s.temperature = spheres_->temperature();
    s.translational_temperature = s.temperature;
    if (spheres_->observation_time() > 0 && s.collisions > 0) {
      s.compressibility_factor = spheres_->compressibility_factor();
      s.pressure = spheres_->pressure();
      s.collision_rate = spheres_->collision_rate();
    }
  }
  return s;
}

std::vector<Vec3> EventDrivenSimulation::unwrapped_centres() const {
  return cubes_ ? cubes_->unwrapped_positions() : spheres_->unwrapped_positions();
}

std::vector<Vec3> EventDrivenSimulation::wrapped_centres() const {
  if (cubes_) return cubes_->wrapped_positions();
  std::vector<Vec3> x = spheres_->unwrapped_positions();
  for (Vec3& p : x) {
    Image image{0, 0, 0};
    spheres_->box().wrap(p, image);
  }
  return x;
}

void EventDrivenSimulation::check_no_overlaps() const {
  if (cubes_)
    cubes_->check_no_overlaps();
  else
    spheres_->check_no_overlaps();
}

System EventDrivenSimulation::frame() const {
  if (!cubes_) {
    System s = system_;
    spheres_->write_to(s);
    return s;
  }
  System s;
  s.box = cubes_->box();
  s.time = cubes_->time();
  s.species.add({"cube", 1.0, 0.5 * edge_});
  const std::vector<Vec3> x = cubes_->wrapped_positions();
  const std::vector<Vec3> v = cubes_->velocities();
  const std::vector<Vec3> omega = cubes_->angular_velocities();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t k =
        s.particles.add(x[i], v[i], 1.0, 0.5 * edge_, 0, static_cast<std::int64_t>(i));
    s.particles.image[k] = cubes_->images()[i];
    s.particles.omega[k] = omega[i];
  }
  return s;
}

void EventDrivenSimulation::write_trajectory_frame(std::ostream& out) const {
  const System s = frame();
  ExtxyzColumns columns = default_extxyz_columns(s);
  if (cubes_) {
    columns.omega = columns.orientation = true;
    columns.orientations = cubes_->orientations();
  }
  write_extxyz_frame(out, s, columns);
}

std::string event_driven_thermo_header() {
  return "time,collisions,temperature,temperature_translational,temperature_rotational,"
         "compressibility_factor,pressure,packing_fraction,collision_rate,cubatic_order";
}

namespace {

/// 2: the input's fingerprint follows the layout version.
constexpr std::uint32_t kLayoutVersion = 2;
constexpr const char* kResumeHint = "resume with the input file that wrote the checkpoint";

}  // namespace

std::uint64_t EventDrivenSimulation::sample_count(const EventDrivenSchedule& schedule) {
  return std::max<std::uint64_t>(
      static_cast<std::uint64_t>(std::llround(schedule.duration / schedule.sample_every)), 1);
}

std::string EventDrivenSimulation::checkpoint_path_for(const std::string& pattern,
                                                       std::uint64_t sample) {
  std::string p = pattern;
  for (const std::string key : {"{sample}", "{step}"})
    for (auto at = p.find(key); at != std::string::npos; at = p.find(key))
      p.replace(at, key.size(), std::to_string(sample));
  return p;
}

std::optional<std::uint64_t> EventDrivenSimulation::resumed_sample() const {
  if (!resume_) return std::nullopt;
  return resume_->sample;
}

void EventDrivenSimulation::load_checkpoint(const std::string& path) {
  load_state(read_checkpoint(path), path);
}

void EventDrivenSimulation::load_state(const std::vector<unsigned char>& payload,
                                       const std::string& source) {
  const char* shape = has_cubes() ? "cube" : "sphere";
  try {
    ByteReader r(payload);
    const auto magic = r.get<std::uint32_t>();
    if (magic == kSimulationStateMagic)
      throw Error(
          "the checkpoint was written by a step-based run (an input without "
          "[event_driven]), not by this event-driven input",
          "checkpoint", "resume it with the step-based input that wrote it");
    if (magic != kEventDrivenStateMagic)
      throw Error("the checkpoint does not hold an event-driven run", "checkpoint", kResumeHint);
    const auto version = r.get<std::uint32_t>();
    if (version != kLayoutVersion)
      throw Error(fmt::format("the checkpoint has event-driven layout {}, this version reads {}",
                              version, kLayoutVersion),
                  "checkpoint", "resume with the mesopart version that wrote it");
    // Structure first: a checkpoint of another input changes nothing.
    std::vector<std::string> notes =
        check_fingerprint(InputFingerprint::load(r), fingerprint_, "checkpoint");
    const std::string saved_shape = r.get_string();
    if (saved_shape != shape)
      throw Error(fmt::format("the checkpoint holds hard {}s, the input describes hard {}s",
                              saved_shape, shape),
                  "checkpoint", kResumeHint);
    // The engine is loaded into a copy first, so a refused checkpoint changes nothing.
    std::unique_ptr<HardSphereMD> spheres;
    std::unique_ptr<HardPolyhedronMD> cubes;
    if (cubes_) {
      cubes = std::make_unique<HardPolyhedronMD>(*cubes_);
      cubes->load_state(r);
    } else {
      spheres = std::make_unique<HardSphereMD>(*spheres_);
      spheres->load_state(r);
    }
    ResumePoint p;
    p.source = source;
    p.sample = r.get<std::uint64_t>();
    p.start = r.get<double>();
    p.sample_every = r.get<double>();
    p.rdf_every = r.get<std::uint64_t>();
    p.msd_every = r.get<std::uint64_t>();
    p.trajectory_every = r.get<std::uint64_t>();
    p.last = r.get<EventDrivenSample>();
    p.has_thermo = r.get<std::uint8_t>() != 0;
    p.thermo_bytes = r.get<std::uint64_t>();
    p.has_trajectory = r.get<std::uint8_t>() != 0;
    p.trajectory_bytes = r.get<std::uint64_t>();
    p.has_rdf = r.get<std::uint8_t>() != 0;
    p.rdf = r.get_vector<unsigned char>();
    p.has_msd = r.get<std::uint8_t>() != 0;
    p.msd = r.get_vector<unsigned char>();
    if (!r.at_end()) throw Error("the checkpoint has trailing data", "checkpoint", kResumeHint);
    if (cubes)
      cubes_ = std::move(cubes);
    else
      spheres_ = std::move(spheres);
    resume_ = std::move(p);
    resume_notes_ = std::move(notes);
  } catch (const Error& e) {
    throw Error(e.message(), source, e.hint());
  }
}

EventDrivenSample EventDrivenSimulation::run(
    const EventDrivenSchedule& schedule,
    const std::function<void(std::uint64_t, std::uint64_t)>& progress,
    const std::function<void(double)>& equilibration_progress) {
  if (!(schedule.sample_every > 0) || !(schedule.duration > 0) || !(schedule.equilibrate >= 0))
    throw Error(
        "the event-driven schedule needs duration > 0, sample_every > 0 and "
        "equilibrate >= 0",
        "event_driven");
  diffusion_.reset();
  checkpoints_.clear();
  stopped_at_.reset();
  const std::uint64_t samples = sample_count(schedule);
  const bool thermo_on = !schedule.thermo_path.empty();
  const bool trajectory_on = schedule.trajectory_every > 0 && !schedule.trajectory_path.empty();
  // A loaded checkpoint is used once: take it now.
  const std::optional<ResumePoint> resume = std::move(resume_);
  resume_.reset();
  if (resume) {
    const ResumePoint& p = *resume;
    auto differs = [&](const std::string& what) {
      throw Error(fmt::format("the checkpoint was written with other {} than the input sets", what),
                  p.source, kResumeHint);
    };
    if (p.sample_every != schedule.sample_every) differs("sample_every");
    if (p.rdf_every != schedule.rdf_every || p.has_rdf != (schedule.rdf_every > 0))
      differs("rdf settings");
    if (p.msd_every != schedule.msd_every || p.has_msd != (schedule.msd_every > 0))
      differs("msd settings");
    if (p.trajectory_every != schedule.trajectory_every || p.has_trajectory != trajectory_on)
      differs("trajectory settings");
    if (p.has_thermo != thermo_on) differs("thermo settings");
    if (p.sample > samples)
      throw Error(fmt::format("the checkpoint is at sample {}, past the end of the run ({} "
                              "samples)",
                              p.sample, samples),
                  p.source, "raise [event_driven] time or --steps");
  } else {
    if (schedule.equilibrate > 0) {
      const double t0 = time(), t_end = t0 + schedule.equilibrate;
      std::function<void(double)> report;
      if (equilibration_progress)
        report = [&](double now) { equilibration_progress((now - t0) / schedule.equilibrate); };
      // Progress every N collisions: the events are those of one run_until(t_end).
      if (cubes_)
        cubes_->run_until(t_end, size(), report);
      else
        spheres_->run_until(t_end, size(), report);
      if (equilibration_progress) equilibration_progress(1.0);
    }
    reset_statistics();
  }

  // The same files as the step-based writers': flushed to the disk at every checkpoint, which
  // records their lengths, and on a resume cut back to those before the first append.
  OutputFile thermo, trajectory;
  if (thermo_on) {
    thermo = open_output(schedule.thermo_path, resume.has_value(),
                         event_driven_thermo_header() + '\n');
    if (resume) thermo.resume_at(resume->thermo_bytes, resume->source);
  }
  if (trajectory_on) {
    trajectory = open_output(schedule.trajectory_path, resume.has_value());
    if (resume) trajectory.resume_at(resume->trajectory_bytes, resume->source);
  }
  // Spheres: per species pair (a binary mixture's "small" and "large"); cubes: one kind.
  std::vector<std::string> species_names{"cube"};
  std::vector<int> species(size(), 0);
  if (!has_cubes()) {
    species_names.clear();
    for (int k = 0; k < system_.species.size(); ++k)
      species_names.push_back(system_.species[k].name);
    for (std::size_t i = 0; i < size(); ++i) species[i] = system_.particles.species[i];
  }
  std::optional<RdfAccumulator> rdf;
  if (schedule.rdf_every > 0)
    rdf.emplace(schedule.rdf_r_max * schedule.rdf_length, schedule.rdf_bins,
                static_cast<int>(species_names.size()), species_names);
  std::optional<MsdAccumulator> msd;
  std::vector<std::int64_t> ids(size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  if (schedule.msd_every > 0) msd.emplace(MsdOrigins::single, true);
  if (resume) {
    try {
      if (rdf) {
        ByteReader in(resume->rdf);
        rdf->load_state(in);
      }
      if (msd) {
        ByteReader in(resume->msd);
        msd->load_state(in);
      }
    } catch (const Error& e) {
      throw Error(e.message(), resume->source, e.hint());
    }
  }

  const double start = resume ? resume->start : time();
  auto observe = [&](std::uint64_t k) {
    if (rdf && k % schedule.rdf_every == 0) rdf->add_frame(box(), wrapped_centres(), species);
    if (msd && k % schedule.msd_every == 0)
      msd->add_frame(time() - start, ids, unwrapped_centres());
    if (trajectory && k % schedule.trajectory_every == 0) write_trajectory_frame(*trajectory);
  };
  EventDrivenSample last;
  // The whole run's position after sample k, written atomically. The engine's state is saved
  // verbatim (nothing re-predicted), so writing a checkpoint never changes the run.
  auto write_checkpoint_at = [&](std::uint64_t k) {
    ByteWriter w;
    w.put(kEventDrivenStateMagic);
    w.put(kLayoutVersion);
    fingerprint_.save(w);
    w.put_string(has_cubes() ? "cube" : "sphere");
    if (cubes_)
      cubes_->save_state(w);
    else
      spheres_->save_state(w);
    w.put<std::uint64_t>(k);
    w.put(start);
    w.put(schedule.sample_every);
    w.put<std::uint64_t>(schedule.rdf_every);
    w.put<std::uint64_t>(schedule.msd_every);
    w.put<std::uint64_t>(schedule.trajectory_every);
    w.put(last);
    w.put<std::uint8_t>(thermo_on ? 1 : 0);
    w.put<std::uint64_t>(thermo.sync());
    w.put<std::uint8_t>(trajectory_on ? 1 : 0);
    w.put<std::uint64_t>(trajectory.sync());
    ByteWriter sub;
    if (rdf) rdf->save_state(sub);
    w.put<std::uint8_t>(rdf ? 1 : 0);
    w.put_vector(sub.bytes());
    ByteWriter sub_msd;
    if (msd) msd->save_state(sub_msd);
    w.put<std::uint8_t>(msd ? 1 : 0);
    w.put_vector(sub_msd.bytes());
    const std::string path = checkpoint_path_for(schedule.checkpoint_path, k);
    write_checkpoint(path, w.bytes());
    checkpoints_.push_back(path);
  };

  std::uint64_t first = 1;
  if (resume) {
    last = resume->last;
    first = resume->sample + 1;
  } else {
    observe(0);
    last = sample();
  }
  for (std::uint64_t k = first; k <= samples; ++k) {
    run_until(start + static_cast<double>(k) * schedule.sample_every);
    last = sample();
    reset_statistics();
    if (thermo)
      *thermo << fmt::format(
          "{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},"
          "{:.10g}\n",
          last.time, last.collisions, last.temperature, last.translational_temperature,
          last.rotational_temperature, last.compressibility_factor, last.pressure,
          last.packing_fraction, last.collision_rate, last.cubatic_order);
    observe(k);
    const bool checkpoint_due =
        !schedule.checkpoint_path.empty() &&
        ((schedule.checkpoint_every > 0 && k % schedule.checkpoint_every == 0) ||
         (schedule.checkpoint_final && k == samples));
    // A missed collision shows as an overlap: look every kOverlapCheckEvery samples (an O(N)
    // pass, small next to the collisions of 10 samples) and before every checkpoint, so that a
    // checkpoint never holds a broken state. The check reads the state, it changes nothing.
    if (k % kOverlapCheckEvery == 0 || checkpoint_due) check_no_overlaps();
    if (checkpoint_due) write_checkpoint_at(k);
    if (progress) progress(k, samples);
    if (stop_check_ && k < samples && stop_check_()) {
      // Stopped (SIGINT/SIGTERM): a checkpoint of this sample, unless one was just written,
      // and the analysis files as at the end, so the outputs stop consistently here.
      if (!checkpoint_due && !schedule.checkpoint_path.empty()) {
        check_no_overlaps();
        write_checkpoint_at(k);
      }
      stopped_at_ = k;
      break;
    }
  }
  check_no_overlaps();
  thermo.flush();
  trajectory.flush();

  // Distances in units of the body length; with several species the partial g_AB (every
  // A <= B) and n_AB (B around an A) follow the totals.
  if (rdf && !schedule.rdf_path.empty()) {
    const int kinds = rdf->n_species();
    std::vector<std::string> columns{"r_over_length", "g", "n"};
    std::vector<std::vector<double>> data{rdf->r(), rdf->g_total(), rdf->coordination_total()};
    for (double& r : data[0]) r /= schedule.rdf_length;
    if (kinds > 1) {
      for (int a = 0; a < kinds; ++a)
        for (int b = a; b < kinds; ++b) {
          columns.push_back(fmt::format("g_{}_{}", species_names[a], species_names[b]));
          data.push_back(rdf->g(a, b));
        }
      for (int a = 0; a < kinds; ++a)
        for (int b = 0; b < kinds; ++b) {
          columns.push_back(fmt::format("n_{}_{}", species_names[a], species_names[b]));
          data.push_back(rdf->coordination(a, b));
        }
    }
    CsvTable table(columns);
    for (std::size_t bin = 0; bin < data[0].size(); ++bin) {
      std::vector<double> row;
      for (const auto& column : data) row.push_back(column[bin]);
      table.add_row(row);
    }
    write_file_atomically(schedule.rdf_path, table.str());
  }
  if (msd && !schedule.msd_path.empty()) {
    write_file_atomically(schedule.msd_path, msd->table().str());
    if (schedule.msd_fit) {
      try {
        diffusion_ =
            fit_diffusion(msd->results(), schedule.msd_fit->first, schedule.msd_fit->second);
        if (!schedule.msd_fit_path.empty())
          write_file_atomically(schedule.msd_fit_path, diffusion_fit_table(*diffusion_).str());
      } catch (const Error&) {
        diffusion_.reset();  // too few points in the window: the MSD file is still written
      }
    }
  }
  return last;
}

}  // namespace mesopart
