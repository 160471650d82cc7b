// The Python module's functions: each turns its arguments into the request
// of a use case of the library (eva/app/), runs it without the GIL, and
// returns its report as numpy arrays and dicts with the keys of the result
// file of the command it mirrors. A map argument is a file (loaded for the
// use case, inflated by `inflate`, 0.1 m unless given) or a Map (whose own
// inflation an `inflate` given must equal): both give the same results.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "eva/app/map.h"
#include "eva/sim/flight.h"

namespace eva::python {

namespace py = pybind11;

// A flight: the trajectory array, summary.json's flight fields, every local
// plan and every reference.
struct Flight {
  py::array trajectory;
  py::dict summary;
  py::list plans, references;
};
Flight FlightOf(const FlightLog& log);

Map LoadMapPy(const std::string& path, std::optional<double> resolution, double inflate,
              std::optional<std::vector<double>> bounds, std::optional<double> margin,
              std::optional<py::array> contain, double max_memory_gb);
py::tuple GenerateWorldPy(const std::string& kind, uint32_t seed, std::optional<double> density,
                          std::optional<std::vector<double>> size, double inflate);
py::tuple QueryPy(const Map& map, const py::array& points, bool hessian, const std::string& interp);
Flight FlyPy(const py::object& where, const py::object& start, const py::object& goal,
             const py::object& route, const std::optional<std::string>& config,
             std::optional<double> inflate, const py::kwargs& kwargs);
py::dict PlanReferencePy(const py::object& where, const py::object& start, const py::object& goal,
                         std::optional<double> inflate);
py::dict PlanLocalPy(const py::object& where, const py::object& reference, const py::object& state,
                     std::optional<double> theta, std::optional<double> theta_rate,
                     double reference_dt, std::optional<double> inflate, const py::kwargs& kwargs);
py::dict ReplanPy(const py::object& where, const py::object& log, const std::string& route,
                  int every, bool closed_loop, std::optional<double> inflate,
                  const py::kwargs& kwargs);
py::dict AblatePy(const std::string& suite, const std::optional<std::string>& out, int jobs,
                  int seeds, const std::vector<std::string>& variants, bool overwrite);
py::tuple ReadLogPy(const std::string& path, const std::string& format, const std::string& topic,
                    const std::string& frame, bool skip_bad_rows, bool keep_invalid);
py::dict ComparePy(const py::array& ref, const py::array& est, const std::string& align,
                   double max_dt, bool interpolate, double offset);

}  // namespace eva::python
