// The pieces of the _mesopart extension module, one per front of the library, and the array
// helpers they share. Arrays in and out are NumPy arrays of float64 / int32 / int64.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart::python {

namespace py = pybind11;

void bind_simulation(py::module_& m);
void bind_event_driven(py::module_& m);
void bind_analysis(py::module_& m);

/// An (n, 3) float64 array's rows as Vec3s; ValueError naming `name` for another shape (or
/// another n, when `n` is given).
std::vector<Vec3> vec3_rows(const py::array& a, const char* name, long n = -1);
/// A length-n array of `T` (any numeric dtype converted); ValueError naming `name`.
template <class T>
std::vector<T> column(const py::array& a, const char* name, long n = -1);

/// A view of n rows of `T[width]` at `data`, owned by `owner` (kept alive while the view is);
/// read-only unless `writeable`.
template <class T>
py::array view(T* data, std::size_t n, std::size_t width, py::handle owner, bool writeable);

/// A Box from lengths (3,) or from a dict {lo, hi, periodic}.
Box box_from(const py::object& box);
py::dict box_dict(const Box& box);

}  // namespace mesopart::python
