// Conversions between numpy arrays and eva's types, for the Python module:
// points, trajectories (a structured array t, p, v, a, q), read-only views
// of grids, and JSON objects as Python dicts. Bad input throws eva::Error
// (eva.Error in Python) naming what was given.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "eva/log/trajectory.h"
#include "eva/map/grid_spec.h"

namespace eva::python {

namespace py = pybind11;

// Three finite numbers; `what` names them in the error.
Eigen::Vector3d Point(const py::handle& value, const char* what);
// An (N, 3) array of finite numbers.
std::vector<Eigen::Vector3d> Points(const py::array& array, const char* what);
py::array_t<double> Vector3(const Eigen::Vector3d& v);
py::array PointsArray(const std::vector<Eigen::Vector3d>& points);

// The trajectory dtype: t (s), p (m), v (m/s), a (m/s^2), q (x, y, z, w; body to world).
py::dtype TrajectoryDtype();
py::array TrajectoryArray(const Trajectory& trajectory);
// A structured array of TrajectoryDtype(), or an (N, 4) array t, x, y, z;
// finite, with increasing times.
Trajectory TrajectoryFromArray(const py::array& array);

// origin (m), resolution (m), dims.
py::dict SpecDict(const GridSpec& spec);
// A read-only view of a field stored x fastest, indexed [i, j, k], kept
// alive by `owner`.
template <typename T>
py::array GridView(const std::vector<T>& values, const GridSpec& s, py::handle owner) {
  const py::ssize_t item = sizeof(T);
  py::array a(py::dtype::of<T>(), {s.dims.x(), s.dims.y(), s.dims.z()},
              {item, item * s.dims.x(), item * s.dims.x() * s.dims.y()}, values.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// A JSON value as the Python object json.loads makes of it.
py::object FromJson(const nlohmann::json& value);

}  // namespace eva::python
