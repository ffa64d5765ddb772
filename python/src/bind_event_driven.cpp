// mesopart.EventDriven: an [event_driven] input (exact hard spheres or hard cubes): the whole
// schedule of the input with run(), or free dynamics with run_until(t) and sample().
#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "mesopart/simulation/config_event_driven.hpp"

namespace mesopart::python {

namespace {

py::dict sample_dict(const EventDrivenSample& s) {
  py::dict d;
  d["time"] = s.time;
  d["collisions"] = s.collisions;
  d["temperature"] = s.temperature;
  d["temperature_translational"] = s.translational_temperature;
  d["temperature_rotational"] = s.rotational_temperature;
  d["compressibility_factor"] = s.compressibility_factor;
  d["pressure"] = s.pressure;
  d["packing_fraction"] = s.packing_fraction;
  d["collision_rate"] = s.collision_rate;
  d["cubatic_order"] = s.cubatic_order;
  return d;
}

py::array vec3_copy(const std::vector<Vec3>& rows) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    m(k, 0) = rows[i].x;
    m(k, 1) = rows[i].y;
    m(k, 2) = rows[i].z;
  }
  return a;
}

struct PyEventDriven {
  EventDrivenConfig config;
  bool compressed = false;
  EventDrivenSimulation& sim() { return *config.simulation; }

  /// The input's compression (hard spheres below their packing fraction), once.
  void prepare() {
    if (compressed || !config.compression) return;
    compressed = true;
    py::gil_scoped_release release;
    sim().compress(*config.compression);
  }
};

}  // namespace

void bind_event_driven(py::module_& m) {
  py::class_<PyEventDriven>(m, "EventDriven", R"(An event-driven run of hard spheres or hard
cubes ([event_driven] inputs). run() does the input's schedule (equilibration, samples, its
output files) as `mesopart run` does; run_until(t) advances the exact dynamics to time t.)")
      .def_static(
          "from_toml",
          [](const std::string& path, const std::string& output_dir) {
            BuildOptions options;
            options.output_directory = output_dir;
            return std::make_unique<PyEventDriven>(
                PyEventDriven{build_event_driven_from_toml_file(path, options)});
          },
          py::arg("path"), py::arg("output_dir") = "")
      .def_static(
          "_from_toml_string",
          [](const std::string& text, const std::string& name, const std::string& output_dir) {
            BuildOptions options;
            options.output_directory = output_dir;
            return std::make_unique<PyEventDriven>(
                PyEventDriven{build_event_driven_from_toml_string(text, name, options)});
          },
          py::arg("text"), py::arg("name") = "input.toml", py::arg("output_dir") = "")
      .def(
          "run",
          [](PyEventDriven& e) {
            e.prepare();
            EventDrivenSample last;
            {
              py::gil_scoped_release release;
              last = e.sim().run(e.config.schedule, {}, {});
            }
            return sample_dict(last);
          },
          "The input's whole schedule; returns its last sample")
      .def(
          "run_until",
          [](PyEventDriven& e, double t) {
            if (!(t >= e.sim().time()))
              throw py::value_error("run_until: t must not be before the current time");
            e.prepare();
            py::gil_scoped_release release;
            e.sim().run_until(t);
          },
          py::arg("time"))
      .def("sample", [](PyEventDriven& e) { return sample_dict(e.sim().sample()); },
           "The state now, with the collision statistics since the last reset_statistics()")
      .def("reset_statistics", [](PyEventDriven& e) { e.sim().reset_statistics(); })
      .def_property_readonly("time", [](PyEventDriven& e) { return e.sim().time(); })
      .def_property_readonly("n", [](PyEventDriven& e) { return e.sim().size(); })
      .def_property_readonly("shape", [](PyEventDriven& e) { return e.config.shape; })
      .def_property_readonly("box", [](PyEventDriven& e) { return box_dict(e.sim().box()); })
      .def_property_readonly("packing_fraction",
                             [](PyEventDriven& e) { return e.sim().packing_fraction(); })
      .def_property_readonly(
          "positions", [](PyEventDriven& e) { return vec3_copy(e.sim().wrapped_centres()); },
          "(n, 3) centres in the box (a copy: the engine stores them at each body's last event)")
      .def_property_readonly("unwrapped_positions", [](PyEventDriven& e) {
        return vec3_copy(e.sim().unwrapped_centres());
      });
}

}  // namespace mesopart::python
