#include "numpy_arrays.h"

#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "eva/common/error.h"

namespace eva::python {

Eigen::Vector3d Point(const py::handle& value, const char* what) {
  std::vector<double> v;
  try {
    v = py::cast<std::vector<double>>(value);
  } catch (const py::cast_error&) {
    throw Error(std::string(what) + " must be three numbers");
  }
  if (v.size() != 3) throw Error(std::string(what) + " must be three numbers (x, y, z)");
  const Eigen::Vector3d p(v[0], v[1], v[2]);
  if (!p.allFinite()) throw Error(std::string(what) + " must be finite");
  return p;
}

// An (N, 3) float64 array of finite points.
std::vector<Eigen::Vector3d> Points(const py::array& array, const char* what) {
  if (array.ndim() != 2 || array.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d) {
      shape += (d > 0 ? ", " : "") + std::to_string(array.shape(d));
    }
    throw Error(std::string(what) + " must be an (N, 3) array, got shape " + shape + ")");
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw Error(std::string(what) + " must hold numbers, got dtype " +
                py::str(array.dtype()).cast<std::string>());
  }
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  const auto r = values.unchecked<2>();
  std::vector<Eigen::Vector3d> points(r.shape(0));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    points[i] = {r(i, 0), r(i, 1), r(i, 2)};
    if (!points[i].allFinite()) {
      throw Error(std::string(what) + ": row " + std::to_string(i) + " is not finite");
    }
  }
  return points;
}

py::array_t<double> Vector3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::dict SpecDict(const GridSpec& s) {
  py::dict d;
  d["origin"] = Vector3(s.origin_m);
  d["resolution"] = s.resolution_m;
  d["dims"] = py::make_tuple(s.dims.x(), s.dims.y(), s.dims.z());
  return d;
}

// The trajectory dtype: t (s), p (m), v (m/s), a (m/s^2), q (x, y, z, w; body to world).
py::dtype TrajectoryDtype() {
  py::list fields;
  fields.append(py::make_tuple("t", "f8"));
  for (const char* name : {"p", "v", "a"}) fields.append(py::make_tuple(name, "f8", 3));
  fields.append(py::make_tuple("q", "f8", 4));
  return py::dtype::from_args(fields);
}

py::array TrajectoryArray(const Trajectory& t) {
  py::array a(TrajectoryDtype(),
              std::vector<py::ssize_t>{static_cast<py::ssize_t>(t.samples.size())});
  auto* out = static_cast<double*>(a.mutable_data());
  for (const TrajectorySample& s : t.samples) {
    *out++ = s.t_s;
    for (const Eigen::Vector3d* v : {&s.position_m, &s.velocity_mps, &s.acceleration_mps2}) {
      for (int k = 0; k < 3; ++k) *out++ = (*v)[k];
    }
    for (double c : {s.orientation.x(), s.orientation.y(), s.orientation.z(), s.orientation.w()}) {
      *out++ = c;
    }
  }
  return a;
}

// A structured array of TrajectoryDtype(), or a (N, 4) array t, x, y, z.
Trajectory TrajectoryFromArray(const py::array& a) {
  Trajectory t;
  if (a.dtype().kind() == 'V') {
    if (!a.dtype().is(TrajectoryDtype()) &&
        py::str(a.dtype()).cast<std::string>() != py::str(TrajectoryDtype()).cast<std::string>()) {
      throw Error("a trajectory must have eva's dtype (t, p, v, a, q), got " +
                  py::str(a.dtype()).cast<std::string>());
    }
    const py::array c = py::array::ensure(a, py::array::c_style);
    const auto* in = static_cast<const double*>(c.data());
    for (py::ssize_t i = 0; i < c.size(); ++i) {
      TrajectorySample s;
      s.t_s = *in++;
      for (Eigen::Vector3d* v : {&s.position_m, &s.velocity_mps, &s.acceleration_mps2}) {
        for (int k = 0; k < 3; ++k) (*v)[k] = *in++;
      }
      const double x = in[0], y = in[1], z = in[2], w = in[3];
      in += 4;
      s.orientation = Eigen::Quaterniond(w, x, y, z);
      t.samples.push_back(s);
    }
    t.has_velocity = t.has_acceleration = t.has_orientation = true;
    t.velocity_source = t.acceleration_source = "logged";
  } else {
    if (a.ndim() != 2 || a.shape(1) != 4) {
      throw Error("a trajectory must be eva's structured array or an (N, 4) array t, x, y, z");
    }
    const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    const auto r = v.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i) {
      TrajectorySample s;
      s.t_s = r(i, 0);
      s.position_m = {r(i, 1), r(i, 2), r(i, 3)};
      t.samples.push_back(s);
    }
  }
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const TrajectorySample& s = t.samples[i];
    if (!std::isfinite(s.t_s) || !s.position_m.allFinite()) {
      throw Error("trajectory sample " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(s.t_s > t.samples[i - 1].t_s)) {
      throw Error("trajectory times must increase (sample " + std::to_string(i) + ")");
    }
  }
  return t;
}

py::array PointsArray(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) a.mutable_at(i, k) = points[i][k];
  return a;
}

py::object FromJson(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

}  // namespace eva::python
