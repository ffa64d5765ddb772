// _mesopart: the library's classes for Python (the `mesopart` package wraps it). A library
// Error becomes mesopart.Error (a RuntimeError) with the same message and its `where` and
// `hint` as attributes.
#include <fmt/format.h>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/simulation/contact_laws.hpp"
#include "mesopart/simulation/integrator_styles.hpp"
#include "mesopart/simulation/observer_tables.hpp"
#include "mesopart/simulation/pair_keys.hpp"

namespace mesopart::python {

std::vector<Vec3> vec3_rows(const py::array& a, const char* name, long n) {
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arr || arr.ndim() != 2 || arr.shape(1) != 3 || (n >= 0 && arr.shape(0) != n))
    throw py::value_error(fmt::format("{}: an array of shape ({}, 3) is wanted, not {}", name,
                                      n >= 0 ? std::to_string(n) : "n",
                                      py::str(a.attr("shape")).cast<std::string>()));
  std::vector<Vec3> rows(static_cast<std::size_t>(arr.shape(0)));
  const double* d = arr.data();
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return rows;
}

template <class T>
std::vector<T> column(const py::array& a, const char* name, long n) {
  const auto arr = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arr || arr.ndim() != 1 || (n >= 0 && arr.shape(0) != n))
    throw py::value_error(fmt::format("{}: an array of shape ({},) is wanted, not {}", name,
                                      n >= 0 ? std::to_string(n) : "n",
                                      py::str(a.attr("shape")).cast<std::string>()));
  return {arr.data(), arr.data() + arr.shape(0)};
}
template std::vector<double> column(const py::array&, const char*, long);
template std::vector<std::int64_t> column(const py::array&, const char*, long);
template std::vector<int> column(const py::array&, const char*, long);

template <class T>
py::array view(T* data, std::size_t n, std::size_t width, py::handle owner, bool writeable) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(sizeof(T) * width)};
  if (width > 1) {
    shape.push_back(static_cast<py::ssize_t>(width));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}
template py::array view(double*, std::size_t, std::size_t, py::handle, bool);
template py::array view(int*, std::size_t, std::size_t, py::handle, bool);
template py::array view(std::int64_t*, std::size_t, std::size_t, py::handle, bool);

Box box_from(const py::object& box) {
  const auto vec = [](const py::handle& h, const char* name) {
    try {
      const auto a = h.cast<std::array<double, 3>>();
      return Vec3{a[0], a[1], a[2]};
    } catch (const py::cast_error&) {
      throw py::value_error(fmt::format("{}: three numbers are wanted", name));
    }
  };
  if (py::isinstance<py::dict>(box)) {
    const py::dict d = box.cast<py::dict>();
    if (!d.contains("lo") || !d.contains("hi"))
      throw py::value_error("box: a dict with 'lo' and 'hi' (and optionally 'periodic')");
    std::array<bool, 3> periodic{true, true, true};
    if (d.contains("periodic")) periodic = d["periodic"].cast<std::array<bool, 3>>();
    return Box(vec(d["lo"], "box lo"), vec(d["hi"], "box hi"), periodic);
  }
  const Vec3 l = vec(box, "box lengths");
  if (!(l.x > 0 && l.y > 0 && l.z > 0)) throw py::value_error("box lengths must be > 0");
  return Box({0, 0, 0}, l);
}

py::dict box_dict(const Box& box) {
  py::dict d;
  d["lo"] = py::make_tuple(box.lo().x, box.lo().y, box.lo().z);
  d["hi"] = py::make_tuple(box.hi().x, box.hi().y, box.hi().z);
  d["lengths"] = py::make_tuple(box.length(0), box.length(1), box.length(2));
  d["periodic"] = py::make_tuple(box.periodic(0), box.periodic(1), box.periodic(2));
  return d;
}

}  // namespace mesopart::python

PYBIND11_MODULE(_mesopart, m) {
  namespace py = pybind11;
  using namespace mesopart::python;
  static_assert(sizeof(mesopart::Vec3) == 3 * sizeof(double), "Vec3 views need packed doubles");
  m.doc() = "mesopart's engine: step-based and event-driven simulations, and its analyses";
  m.attr("__version__") = MESOPART_VERSION;
  static py::exception<mesopart::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mesopart::Error& e) {
      py::object instance = py::reinterpret_borrow<py::object>(error.ptr())(e.what());
      instance.attr("message") = e.message();
      instance.attr("where") = e.where();
      instance.attr("hint") = e.hint();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
  m.def(
      "styles",
      [] {
        const auto keys_of = [](const std::vector<mesopart::StyleKey>& keys) {
          py::list out;
          for (const mesopart::StyleKey& k : keys) {
            py::dict key;
            key["name"] = k.name;
            key["type"] = k.type_name();
            // A number (an int for an integer key, so it goes back into a model as one); a
            // bool; a string, a choice, or what a computed default is; or None: required.
            if (k.fallback)
              key["default"] =
                  k.integer ? py::cast(static_cast<long long>(*k.fallback)) : py::cast(*k.fallback);
            else if (k.type == "bool")
              key["default"] = k.default_text == "true";
            else if (!k.type.empty() || !k.default_text.empty())
              key["default"] = k.default_text;
            else
              key["default"] = py::none();
            key["range"] = k.range.describe();
            key["meaning"] = k.meaning;
            out.append(key);
          }
          return out;
        };
        py::dict d;
        py::list integrators, pairs, normal, tangential;
        for (const mesopart::IntegratorStyle& s : mesopart::integrator_styles()) {
          py::dict row;
          row["name"] = s.name;
          row["summary"] = s.summary;
          row["rigid"] = s.rigid;
          row["keys"] = keys_of(s.keys);
          integrators.append(row);
        }
        for (const mesopart::PairStyle& s : mesopart::pair_styles()) {
          py::dict row;
          row["name"] = std::string(s.name);
          row["summary"] = std::string(s.summary);
          const std::vector<const mesopart::PairKeyRow*> rows = mesopart::pair_keys_of(s);
          std::vector<mesopart::StyleKey> key_rows;
          for (const mesopart::PairKeyRow* k : rows) key_rows.push_back(k->key);
          py::list keys = keys_of(key_rows);
          // per_pair: the key may also be given per species pair, in [[pair.coeff]].
          for (std::size_t i = 0; i < rows.size(); ++i)
            keys[i].cast<py::dict>()["per_pair"] = rows[i]->field != nullptr;
          row["keys"] = keys;
          pairs.append(row);
        }
        for (const mesopart::NormalLawRow& s : mesopart::normal_laws()) {
          py::dict row;
          row["name"] = s.name;
          row["summary"] = s.summary;
          row["keys"] = keys_of(s.keys);
          row["default_tangential"] = s.default_tangential;
          normal.append(row);
        }
        for (const mesopart::TangentialLawRow& s : mesopart::tangential_laws()) {
          py::dict row;
          row["name"] = s.name;
          row["summary"] = s.summary;
          row["keys"] = keys_of(s.keys);
          tangential.append(row);
        }
        d["integrator"] = integrators;
        d["pair"] = pairs;
        d["granular.normal"] = normal;
        d["granular.tangential"] = tangential;
        const auto observers_of = [&](const std::vector<mesopart::ObserverRow>& rows) {
          static const char* const families[] = {"particles", "granular", "bodies"};
          py::list out;
          for (const mesopart::ObserverRow& r : rows) {
            py::dict row;
            row["name"] = std::string(r.name());
            row["table"] = r.path;
            row["summary"] = r.summary;
            row["family"] = families[static_cast<int>(r.family)];
            row["keys"] = keys_of(r.keys);
            out.append(row);
          }
          return out;
        };
        d["output"] = observers_of(mesopart::output_rows());
        d["analysis"] = observers_of(mesopart::analysis_rows());
        return d;
      },
      "The styles a model may name, from the engine's own tables: [integrator] styles and the "
      "[granular] contact laws and the [[pair]] styles, each with its keys (type, default, range, "
      "meaning; for pair styles also per_pair: the key may be given per species pair)");
  bind_simulation(m);
  bind_event_driven(m);
  bind_analysis(m);
}
