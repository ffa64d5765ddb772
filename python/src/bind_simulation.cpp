// mesopart.Simulation: a step-based run built from a TOML input (or the same model given as a
// dict by the Python side), run step by step with the GIL released, its particles seen as
// NumPy views without a copy, Python callbacks as observers.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "bindings.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/observers/writers.hpp"

namespace mesopart::python {

namespace {

class PySimulation;

/// A Python function called every `every` steps with the Simulation. What it raises stops the
/// run as a library Error would (outputs flushed, failed.ckpt written); the Python exception is
/// kept and raised again from run(). A KeyboardInterrupt (Ctrl-C while the callback's Python
/// code ran) stops it as Ctrl-C between steps does: after this step, with its checkpoint.
class PythonCallback final : public Observer {
 public:
  PythonCallback(py::function fn, std::uint64_t every, PySimulation* owner)
      : Observer(every), fn_(std::move(fn)), owner_(owner) {}
  std::string name() const override { return "python callback"; }
  void observe(const Simulation& sim) override;
  /// Drops the Python objects with the GIL held (the Simulation may be destroyed without it).
  ~PythonCallback() override {
    py::gil_scoped_acquire gil;
    fn_ = py::function();
  }

 private:
  py::function fn_;
  PySimulation* owner_;
};

class PySimulation {
 public:
  explicit PySimulation(RunConfig config) : config_(std::move(config)) {
    failure_path_ = (std::filesystem::path(config_.output_directory) / "failed.ckpt").string();
    sim().set_failure_handler([path = failure_path_](const Simulation& s) {
      try {
        CheckpointWriter::write(s, path);
      } catch (const Error&) {
        // The run's own error is what the caller needs to see.
      }
    });
  }

  static std::unique_ptr<PySimulation> from_file(const std::string& path,
                                                 const std::string& output_dir,
                                                 const std::string& resume) {
    BuildOptions options;
    options.output_directory = output_dir;
    options.resume = !resume.empty();
    auto s = std::make_unique<PySimulation>(build_from_toml_file(path, options));
    if (!resume.empty()) s->resume(resume);
    return s;
  }

  static std::unique_ptr<PySimulation> from_string(const std::string& text, const std::string& name,
                                                   const std::string& output_dir,
                                                   const py::object& particles,
                                                   const std::string& resume) {
    BuildOptions options;
    options.output_directory = output_dir;
    options.resume = !resume.empty();
    if (!particles.is_none()) options.start_frame = std::make_shared<Frame>(frame_from(particles));
    auto s = std::make_unique<PySimulation>(build_from_toml_string(text, name, options));
    if (!resume.empty()) s->resume(resume);
    return s;
  }

  Simulation& sim() { return *config_.simulation; }
  const RunConfig& config() const { return config_; }

  std::uint64_t run(std::optional<std::uint64_t> steps) {
    prepare();
    const std::uint64_t n =
        steps ? *steps : (config_.steps > system().step ? config_.steps - system().step : 0);
    const bool observe_start = !started_ && !config_.resume;
    started_ = true;
    std::uint64_t done = 0;
    auto last_check = std::chrono::steady_clock::now();
    bool interrupted = false;
    sim().set_stop_check([&] {
      // Ctrl-C: Python's handler only sets a flag, which the interpreter reads with the GIL.
      const auto now = std::chrono::steady_clock::now();
      if (interrupt_) return true;  // Ctrl-C arrived while a callback ran (observe below)
      if (now - last_check < std::chrono::milliseconds(100)) return false;
      last_check = now;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) interrupted = true;
      return interrupted;
    });
    try {
      py::gil_scoped_release release;
      done = sim().run(n, observe_start);
    } catch (const Error&) {
      sim().set_stop_check({});
      if (pending_) {
        const auto e = std::move(pending_);
        e->restore();
        throw py::error_already_set();
      }
      throw;
    }
    sim().set_stop_check({});
    if (interrupted || interrupt_) {
      // As the CLI does on SIGINT: a checkpoint of the step reached, then the exception.
      const std::string path =
          config_.checkpoint.enabled
              ? CheckpointWriter(config_.checkpoint.path, 0).path_for(system().step)
              : (std::filesystem::path(config_.output_directory) / "interrupted.ckpt").string();
      CheckpointWriter::write(sim(), path);
      if (interrupt_) {
        const auto e = std::move(interrupt_);
        e->restore();
      }
      throw py::error_already_set();
    }
    if (config_.checkpoint.enabled && config_.checkpoint.write_final)
      CheckpointWriter::write(sim(),
                              CheckpointWriter(config_.checkpoint.path, 0).path_for(system().step));
    return done;
  }

  void add_callback(py::function fn, std::uint64_t every) {
    if (every == 0) throw py::value_error("every: a callback needs every >= 1");
    sim().add_observer(std::make_unique<PythonCallback>(std::move(fn), every, this));
  }
  void set_pending(std::shared_ptr<py::error_already_set> e) { pending_ = std::move(e); }
  /// A KeyboardInterrupt raised inside a callback (Ctrl-C while Python code ran): the run
  /// stops after this step as on a signal, not as on a failed callback.
  void set_interrupt(std::shared_ptr<py::error_already_set> e) { interrupt_ = std::move(e); }

  void checkpoint(const std::string& path) { CheckpointWriter::write(sim(), path); }

  py::dict thermo() {
    prepare();
    sim().compute_forces({true, true});
    const ThermoSample t = sim().thermo();
    py::dict d;
    d["step"] = t.step;
    d["time"] = t.time;
    d["temperature"] = t.temperature;
    d["kinetic_energy"] = t.kinetic_energy;
    d["potential_energy"] = t.potential_energy;
    d["total_energy"] = t.total_energy;
    d["pressure"] = t.pressure;
    d["pxx"] = t.pressure_tensor(0, 0);
    d["pyy"] = t.pressure_tensor(1, 1);
    d["pzz"] = t.pressure_tensor(2, 2);
    d["density"] = t.number_density;
    if (!system().bodies.empty()) {
      d["temperature_translational"] = t.translational_temperature;
      d["temperature_rotational"] = t.rotational_temperature;
    }
    return d;
  }

  /// New positions for every particle (storage order, as the views): wrapped into the box with
  /// the image counters kept, forces evaluated again. The neighbour list rebuilds itself when
  /// a particle moved by half the skin.
  void set_positions(const py::array& a) {
    if (!system().bodies.empty())
      throw py::value_error(
          "positions: a run with rigid bodies moves its member spheres with the bodies");
    ParticleData& p = system().particles;
    const auto rows = vec3_rows(a, "positions", static_cast<long>(p.n_local()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!std::isfinite(rows[i].x) || !std::isfinite(rows[i].y) || !std::isfinite(rows[i].z))
        throw py::value_error(fmt::format("positions: row {} is not finite", i));
      Vec3 x = rows[i];
      Image img = p.image[i];
      system().box.wrap(x, img);
      p.x[i] = x;
      p.image[i] = img;
    }
    if (sim().is_set_up()) sim().compute_forces({});
  }

  System& system() { return sim().system(); }

  void prepare() {
    if (prepared_) return;
    prepared_ = true;
    if (config_.minimize.enabled && !config_.resume) minimize_before_run(config_);
    if (!sim().is_set_up()) sim().setup();
  }

 private:
  void resume(const std::string& path) {
    try {
      sim().load_state(read_checkpoint(path));
    } catch (const Error& e) {
      throw Error(e.message(), e.where() == "checkpoint" ? path : e.where(), e.hint());
    }
  }

  static Frame frame_from(const py::object& particles) {
    const py::dict d = particles.cast<py::dict>();
    for (const auto& item : d) {
      const std::string key = item.first.cast<std::string>();
      static const char* known[] = {"positions", "species", "velocities", "radii", "masses",
                                    "tags", "omega", "images"};
      if (std::find_if(std::begin(known), std::end(known),
                       [&](const char* k) { return key == k; }) == std::end(known))
        throw py::value_error(fmt::format(
            "particles: unknown array '{}' (positions, species, velocities, radii, masses, tags, "
            "omega, images)",
            key));
    }
    if (!d.contains("positions") || !d.contains("species"))
      throw py::value_error("particles: 'positions' and 'species' are required");
    Frame f;
    f.where = "particles arrays";
    f.x = vec3_rows(d["positions"], "positions");
    const long n = static_cast<long>(f.x.size());
    const py::object species = d["species"];
    if (py::isinstance<py::str>(species))
      f.species.assign(f.x.size(), species.cast<std::string>());
    else
      f.species = species.cast<std::vector<std::string>>();
    if (static_cast<long>(f.species.size()) != n)
      throw py::value_error(
          fmt::format("species: {} names for {} positions", f.species.size(), n));
    f.has_species_name = true;
    if (d.contains("velocities")) {
      f.v = vec3_rows(d["velocities"], "velocities", n);
      f.has_velocity = true;
    }
    if (d.contains("omega")) {
      f.omega = vec3_rows(d["omega"], "omega", n);
      f.has_omega = true;
    }
    if (d.contains("radii")) {
      f.radius = column<double>(d["radii"], "radii", n);
      f.has_radius = true;
    }
    if (d.contains("masses")) {
      f.mass = column<double>(d["masses"], "masses", n);
      f.has_mass = true;
    }
    if (d.contains("tags")) {
      f.id = column<std::int64_t>(d["tags"], "tags", n);
      f.has_id = true;
    }
    if (d.contains("images")) {
      const auto arr = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(
          d["images"]);
      if (!arr || arr.ndim() != 2 || arr.shape(0) != n || arr.shape(1) != 3)
        throw py::value_error(fmt::format("images: an array of shape ({}, 3) is wanted", n));
      f.image.resize(static_cast<std::size_t>(n));
      for (long i = 0; i < n; ++i)
        f.image[static_cast<std::size_t>(i)] = {arr.at(i, 0), arr.at(i, 1), arr.at(i, 2)};
      f.has_image = true;
    }
    return f;
  }

  RunConfig config_;
  std::string failure_path_;
  bool prepared_ = false, started_ = false;
  std::shared_ptr<py::error_already_set> pending_;
  std::shared_ptr<py::error_already_set> interrupt_;
};

void PythonCallback::observe(const Simulation& sim) {
  py::gil_scoped_acquire gil;
  try {
    fn_(py::cast(owner_, py::return_value_policy::reference));
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_KeyboardInterrupt)) {
      owner_->set_interrupt(std::make_shared<py::error_already_set>(std::move(e)));
      return;
    }
    const std::string what = e.what();
    owner_->set_pending(std::make_shared<py::error_already_set>(std::move(e)));
    throw Error(fmt::format("a Python callback raised {}", what),
                fmt::format("step {}", sim.system().step),
                "fix the callback; the last checkpoint is intact, resume from it");
  }
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", R"(A step-based run: soft spheres, DPD, granular
DEM, rigid bodies. Build it with Simulation.from_toml(path) or mesopart.Simulation.from_dict(...)
(the same keys as the TOML input, docs/input-reference.md).

Views (positions, velocities, ...) are NumPy arrays over the engine's own memory, in its storage
order (spatially sorted, and re-sorted as the run goes: use `tags` to identify particles), valid
until the next call that runs steps or changes the particles.)")
      .def_static("from_toml", &PySimulation::from_file, py::arg("path"),
                  py::arg("output_dir") = "", py::arg("resume") = "",
                  "Builds the run of a TOML input; output_dir replaces [output] directory; "
                  "resume: a checkpoint of the same input to continue from")
      .def_static("_from_toml_string", &PySimulation::from_string, py::arg("text"),
                  py::arg("name") = "input.toml", py::arg("output_dir") = "",
                  py::arg("particles") = py::none(), py::arg("resume") = "")
      .def("run", &PySimulation::run, py::arg("steps") = py::none(),
           "Runs `steps` steps (default: to [run] steps); returns the steps done")
      .def("add_callback", &PySimulation::add_callback, py::arg("function"), py::arg("every"),
           "Calls function(sim) every `every` steps (counted from step 0)")
      .def("thermo", &PySimulation::thermo, "The thermo row of the current state, as a dict")
      .def("checkpoint", &PySimulation::checkpoint, py::arg("path"),
           "Writes the whole state (atomically) for Simulation.from_toml(..., resume=path)")
      .def("set_positions", &PySimulation::set_positions, py::arg("positions"))
      .def_property_readonly("step", [](PySimulation& s) { return s.system().step; })
      .def_property_readonly("time", [](PySimulation& s) { return s.system().time; })
      .def_property_readonly("dt", [](PySimulation& s) { return s.system().dt; })
      .def_property_readonly("n", [](PySimulation& s) { return s.system().particles.n_local(); })
      .def_property_readonly("box", [](PySimulation& s) { return box_dict(s.system().box); })
      .def_property_readonly("steps", [](PySimulation& s) { return s.config().steps; },
                             "[run] steps of the input")
      .def_property_readonly("output_dir",
                             [](PySimulation& s) { return s.config().output_directory; })
      .def_property_readonly("species_names",
                             [](PySimulation& s) {
                               std::vector<std::string> names;
                               for (const Species& sp : s.system().species.all())
                                 names.push_back(sp.name);
                               return names;
                             })
      .def_property_readonly(
          "positions",
          [](py::object self) {
            ParticleData& p = self.cast<PySimulation&>().system().particles;
            return view(reinterpret_cast<double*>(p.x.data()), p.n_local(), 3, self, false);
          },
          "(n, 3) wrapped positions, read-only (set_positions writes them)")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            PySimulation& s = self.cast<PySimulation&>();
            ParticleData& p = s.system().particles;
            return view(reinterpret_cast<double*>(p.v.data()), p.n_local(), 3, self, s.system().bodies.empty());
          },
          "(n, 3), writeable (read-only with rigid bodies: the bodies give them)")
      .def_property_readonly(
          "forces",
          [](py::object self) {
            ParticleData& p = self.cast<PySimulation&>().system().particles;
            return view(reinterpret_cast<double*>(p.f.data()), p.n_local(), 3, self, false);
          },
          "(n, 3) forces of the last evaluation, read-only")
      .def_property_readonly(
          "omega",
          [](py::object self) {
            PySimulation& s = self.cast<PySimulation&>();
            ParticleData& p = s.system().particles;
            return view(reinterpret_cast<double*>(p.omega.data()), p.n_local(), 3, self, s.system().bodies.empty());
          },
          "(n, 3) angular velocities, writeable (read-only with rigid bodies)")
      .def_property_readonly("radii",
                             [](py::object self) {
                               ParticleData& p = self.cast<PySimulation&>().system().particles;
                               return view(p.radius.data(), p.n_local(), 1, self, false);
                             })
      .def_property_readonly("masses",
                             [](py::object self) {
                               ParticleData& p = self.cast<PySimulation&>().system().particles;
                               return view(p.mass.data(), p.n_local(), 1, self, false);
                             })
      .def_property_readonly(
          "species",
          [](py::object self) {
            ParticleData& p = self.cast<PySimulation&>().system().particles;
            return view(p.species.data(), p.n_local(), 1, self, false);
          },
          "species index per particle (species_names[k]), read-only")
      .def_property_readonly("tags",
                             [](py::object self) {
                               ParticleData& p = self.cast<PySimulation&>().system().particles;
                               return view(p.tag.data(), p.n_local(), 1, self, false);
                             })
      .def_property_readonly("images", [](py::object self) {
        ParticleData& p = self.cast<PySimulation&>().system().particles;
        return view(reinterpret_cast<std::int32_t*>(p.image.data()), p.n_local(), 3, self, false);
      });
}

}  // namespace mesopart::python
