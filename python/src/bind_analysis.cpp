// mesopart.analysis: the library's analyses on plain arrays (of a run, of a file, of anything),
// the same code the on-the-fly analyses and `mesopart analyze` use.
#include <pybind11/stl.h>

#include <fmt/format.h>

#include "bindings.hpp"
#include "mesopart/analysis/coordination.hpp"
#include "mesopart/analysis/msd.hpp"
#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/analysis/rdf.hpp"
#include "mesopart/fibres/fibre_clusters.hpp"
#include "mesopart/fibres/fibre_conductance.hpp"

namespace mesopart::python {

namespace {

py::array_t<double> numbers(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

std::vector<Quat> quaternions(const py::array& a) {
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arr || arr.ndim() != 2 || arr.shape(1) != 4)
    throw py::value_error("orientations: an array of shape (n, 4), quaternions (w, x, y, z)");
  std::vector<Quat> q(static_cast<std::size_t>(arr.shape(0)));
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    q[i] = {arr.at(k, 0), arr.at(k, 1), arr.at(k, 2), arr.at(k, 3)};
  }
  return q;
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::module_ a = m.def_submodule("analysis", "Analyses on arrays");
  a.def(
      "rdf",
      [](const py::list& frames, const py::object& box, double r_max, int bins,
         const py::object& species, int n_species) {
        const Box b = box_from(box);
        RdfAccumulator acc(r_max, bins, n_species);
        for (const py::handle& frame : frames) {
          const auto x = vec3_rows(frame.cast<py::array>(), "positions");
          std::vector<int> s(x.size(), 0);
          if (!species.is_none())
            s = column<int>(species.cast<py::array>(), "species", static_cast<long>(x.size()));
          for (int k : s)
            if (k < 0 || k >= n_species)
              throw py::value_error(fmt::format("species: {} is outside 0..{}", k, n_species - 1));
          acc.add_frame(b, x, s);
        }
        py::dict d;
        d["r"] = numbers(acc.r());
        d["g"] = numbers(acc.g_total());
        d["n"] = numbers(acc.coordination_total());
        for (int i = 0; i < n_species; ++i)
          for (int j = i; j < n_species && n_species > 1; ++j)
            d[py::str(fmt::format("g_{}_{}", i, j))] = numbers(acc.g(i, j));
        return d;
      },
      py::arg("frames"), py::arg("box"), py::arg("r_max"), py::arg("bins") = 100,
      py::arg("species") = py::none(), py::arg("n_species") = 1,
      R"(g(r) of a list of (n, 3) position arrays in `box` (lengths, or a dict lo/hi/periodic);
returns {r, g, n} (n: the mean number within r) and g_a_b per species pair.)");
  a.def(
      "msd",
      [](const std::vector<double>& times, const py::list& frames, const py::object& tags,
         const std::string& origins, bool remove_drift) {
        if (times.size() != frames.size())
          throw py::value_error(fmt::format("msd: {} times for {} frames", times.size(),
                                            frames.size()));
        if (origins != "all" && origins != "single")
          throw py::value_error("origins: 'all' or 'single'");
        MsdAccumulator acc(origins == "all" ? MsdOrigins::all : MsdOrigins::single, remove_drift);
        for (std::size_t f = 0; f < times.size(); ++f) {
          const auto x = vec3_rows(frames[f].cast<py::array>(), "unwrapped positions");
          std::vector<std::int64_t> t(x.size());
          for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<std::int64_t>(i);
          if (!tags.is_none())
            t = column<std::int64_t>(tags.cast<py::array>(), "tags", static_cast<long>(x.size()));
          acc.add_frame(times[f], t, x);
        }
        std::vector<double> lag, msd;
        for (const MsdPoint& p : acc.results()) {
          lag.push_back(p.lag);
          msd.push_back(p.msd);
        }
        py::dict d;
        d["lag"] = numbers(lag);
        d["msd"] = numbers(msd);
        return d;
      },
      py::arg("times"), py::arg("frames"), py::arg("tags") = py::none(),
      py::arg("origins") = "all", py::arg("remove_drift") = true,
      R"(Mean-squared displacement of unwrapped (n, 3) frames at `times` (evenly spaced for
origins='all'); the same tags in every frame, in any order.)");
  a.def(
      "diffusion",
      [](const std::vector<double>& lag, const std::vector<double>& msd, double t_min,
         double t_max) {
        const DiffusionFit fit = fit_diffusion(lag, msd, t_min, t_max);
        py::dict d;
        d["D"] = fit.diffusion;
        d["error"] = fit.diffusion_error;
        return d;
      },
      py::arg("lag"), py::arg("msd"), py::arg("t_min"), py::arg("t_max"),
      "The Einstein fit MSD = 6 D t + c over lags in [t_min, t_max]");
  a.def(
      "coordination",
      [](const py::array& positions, const py::array& radii, const py::object& box,
         double tolerance, bool remove_rattlers, int rattler_threshold) {
        const Box b = box_from(box);
        const auto x = vec3_rows(positions, "positions");
        const auto r = column<double>(radii, "radii", static_cast<long>(x.size()));
        ParticleData p;
        for (std::size_t i = 0; i < x.size(); ++i) {
          Vec3 xi = x[i];
          Image img{0, 0, 0};
          b.wrap(xi, img);
          p.add(xi, {}, 1.0, r[i], 0, static_cast<std::int64_t>(i));
        }
        CoordinationOptions opt;
        opt.contact_tolerance = tolerance;
        opt.remove_rattlers = remove_rattlers;
        opt.rattler_threshold = rattler_threshold;
        const CoordinationResult c = coordination(p, b, opt);
        py::dict d;
        d["mean"] = c.mean;
        d["histogram"] = c.histogram;
        d["z"] = c.z;
        d["rattlers"] = c.rattlers;
        return d;
      },
      py::arg("positions"), py::arg("radii"), py::arg("box"), py::arg("tolerance") = 0.0,
      py::arg("remove_rattlers") = false, py::arg("rattler_threshold") = 4,
      "Contact numbers (|r_ij| < r_i + r_j + tolerance) of spheres; z[i] = -1 for a rattler");
  a.def(
      "nematic_order",
      [](const py::array& axes) {
        const NematicOrder o = nematic_order(vec3_rows(axes, "axes"));
        py::dict d;
        d["S"] = o.s2;
        d["director"] = py::make_tuple(o.director.x, o.director.y, o.director.z);
        return d;
      },
      py::arg("axes"), "Nematic order S2 and director of (n, 3) rod axes");
  a.def(
      "fibre_network",
      [](const py::array& centres, const py::array& axes, const py::object& lengths,
         const py::object& diameters, const py::object& box, double delta,
         std::optional<int> conductance_axis, const std::string& law, double r0, double xi) {
        const auto c = vec3_rows(centres, "centres");
        const auto u = vec3_rows(axes, "axes", static_cast<long>(c.size()));
        const auto per_fibre = [&](const py::object& v, const char* name) {
          if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
            return std::vector<double>(c.size(), v.cast<double>());
          return column<double>(v.cast<py::array>(), name, static_cast<long>(c.size()));
        };
        FibreSet f;
        f.box = box_from(box);
        const auto l = per_fibre(lengths, "lengths");
        const auto d = per_fibre(diameters, "diameters");
        for (std::size_t i = 0; i < c.size(); ++i) f.add(c[i], u[i], l[i], d[i]);
        check_fibres(f, delta, "fibre_network");
        const FibreNetwork net = analyse_fibre_network(f, delta);
        const FibreNetworkSummary& s = net.summary;
        py::dict r;
        r["fibres"] = s.fibres;
        r["contacts"] = s.contacts;
        r["clusters"] = s.clusters;
        r["largest_fraction"] = s.largest_fraction;
        r["mean_cluster_size"] = s.mean_cluster_size;
        r["contacts_per_fibre"] = s.contacts_per_fibre;
        r["wraps"] = s.wraps;
        r["spans"] = s.spans;
        if (conductance_axis) {
          ResistorModel model;
          if (law != "constant" && law != "tunnelling")
            throw py::value_error("law: 'constant' or 'tunnelling'");
          model.law = law == "constant" ? ResistorModel::Law::constant
                                        : ResistorModel::Law::tunnelling;
          model.r0 = r0;
          model.xi = xi;
          ConductanceOptions options;
          options.electrode_delta = delta;
          const ConductanceResult g =
              fibre_conductance(f, net.contacts, *conductance_axis, model, options);
          r["conductance"] = g.conductance;
          r["backbone_fraction"] = g.backbone_fraction;
        }
        return r;
      },
      py::arg("centres"), py::arg("axes"), py::arg("lengths"), py::arg("diameters"),
      py::arg("box"), py::arg("delta") = 0.0, py::arg("conductance_axis") = py::none(),
      py::arg("law") = "constant", py::arg("r0") = 1.0, py::arg("xi") = 1.0,
      R"(The contact network of spherocylinders (centres, unit axes, tip-to-tip lengths and
diameters, per fibre or one for all) connected when their surfaces come within `delta`:
clusters, the largest cluster's fraction, whether a cluster wraps each periodic axis, and with
conductance_axis the Kirchhoff conductance along it (resistor law constant or tunnelling, R0,
xi), as [analysis.fibre_network] computes them.)");
  a.def(
      "cubatic_order",
      [](const py::array& orientations) { return cubatic_order(quaternions(orientations)); },
      py::arg("orientations"), "Cubatic order P4 of (n, 4) quaternions (w, x, y, z)");
}

}  // namespace mesopart::python
