// The Python module `eva`: the library's use cases (eva/app/) with numpy in
// and out. The functions are in use_case_bindings.h, the conversions in
// numpy_arrays.h; this file names them, with their documentation. Errors
// raise eva.Error, a ValueError, with the library's messages; the library's
// warnings are Python warnings (UserWarning).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "eva/app/map_info.h"
#include "eva/common/error.h"
#include "eva/log/log_info_json.h"
#include "eva/log/trajectory_io.h"
#include "numpy_arrays.h"
#include "use_case_bindings.h"

namespace eva::python {
namespace {

// A property of Map: a read-only view of one of its grids, kept alive by the Map.
template <typename Grid>
py::cpp_function GridProperty(Grid grid) {
  return py::cpp_function([grid](py::object self) {
    const Map& map = self.cast<const Map&>();
    return GridView(grid(map), map.spec(), self);
  });
}

void BindMap(py::module_& m) {
  py::class_<Map>(m, "Map",
                  "A map as read (the true map), the inflation the planner puts around its\n"
                  "obstacles, and the inflated map's signed distance field (ESDF).")
      .def_property_readonly(
          "esdf",
          [](py::object self) {
            const Map& map = self.cast<const Map&>();
            {
              py::gil_scoped_release release;
              map.field();
            }
            return GridView(map.field().values(), map.spec(), self);
          },
          "The ESDF (m, float32) of the inflated map at the voxel centres, indexed [i, j, k]:\n"
          "a read-only view, no copy. Negative inside obstacles.")
      .def_property_readonly(
          "occupancy",
          GridProperty([](const Map& map) -> const auto& { return map.inflated_grid().cells(); }),
          "The inflated occupancy (uint8, 1 occupied), indexed [i, j, k]: a read-only view.")
      .def_property_readonly(
          "true_occupancy",
          GridProperty([](const Map& map) -> const auto& { return map.true_grid().cells(); }),
          "The occupancy as read, before inflation (the map flights collide with).")
      .def_property_readonly("inflation_radius", &Map::inflation_radius_m,
                             "The planner's inflation radius (m).")
      .def_property_readonly(
          "spec", [](const Map& map) { return SpecDict(map.spec()); },
          "origin (min corner, m), resolution (m), dims (voxels along x, y, z).")
      .def_property_readonly(
          "summary",
          [](const Map& map) {
            const MapLoadSummary s = map.summary();
            return py::dict(py::arg("path") = s.path, py::arg("format") = s.format,
                            py::arg("points") = s.points,
                            py::arg("bounds_source") = s.bounds_source,
                            py::arg("load_ms") = s.load_ms);
          },
          "What was read: path, format, points, bounds_source, load_ms.")
      .def_property_readonly(
          "info", [](const Map& map) { return FromJson(MapInfoJson(map)); },
          "What `eva map info --json` reports of the map (the grid, occupancy, distances).")
      .def("query", &QueryPy, py::arg("points"), py::arg("hessian") = false,
           py::arg("interp") = "tricubic",
           "query(points, hessian=False, interp='tricubic') -> (distance, gradient[, hessian])\n\n"
           "The interpolated distance (N,), gradient (N, 3) and, if asked, Hessian (N, 3, 3) at\n"
           "an (N, 3) array of points (m), as `eva map query`. interp: tricubic, trilinear or\n"
           "trilinear-fd. Points outside the grid take the values of the nearest point inside.");
  m.def("load_map", &LoadMapPy, py::arg("path"), py::arg("resolution") = py::none(),
        py::arg("inflate") = 0.1, py::arg("bounds") = py::none(), py::arg("margin") = py::none(),
        py::arg("contain") = py::none(), py::arg("max_memory_gb") = 4.0,
        "load_map(path, resolution=None, inflate=0.1, bounds=None, margin=None, contain=None,\n"
        "         max_memory_gb=4.0) -> Map\n\n"
        "A map file (PCD, mesh, OctoMap .bt/.ot, or a scenario YAML) as eva map info reads it:\n"
        "the map as read, and `inflate` m of inflation for the planner and the field. Every\n"
        "function that takes a map gives the same results for the Map as for its file.\n"
        "resolution: voxel size (m; default the file's or 0.1); bounds: (xmin, ymin, zmin,\n"
        "xmax, ymax, zmax); without bounds the grid holds the data and the (N, 3) points\n"
        "`contain` with `margin` m around each. Grids needing more than max_memory_gb are\n"
        "refused.");
  m.def("generate_world", &GenerateWorldPy, py::arg("kind"), py::arg("seed") = 1,
        py::arg("density") = py::none(), py::arg("size") = py::none(), py::arg("inflate") = 0.1,
        "generate_world(kind, seed=1, density=None, size=None, inflate=0.1) -> (Map, scenario)\n\n"
        "One of eva's worlds (kind: forest, gate, ring, gap, room; as `eva map gen`): the map\n"
        "with `inflate` m of inflation, as its scenario file loads, and its scenario (start,\n"
        "goal, bounds, resolution).");
}

void BindPlanner(py::module_& m) {
  py::class_<Flight>(m, "Flight", "A simulated flight.")
      .def_readonly("trajectory", &Flight::trajectory,
                    "What was flown: a structured array t, p, v, a, q (x, y, z, w).")
      .def_readonly("summary", &Flight::summary,
                    "The flight's summary: eva fly's summary.json without its description of\n"
                    "the run (map, start, goal, planner, ...).")
      .def_readonly("plans", &Flight::plans, "Every local plan: t, knots (N, 3), solve_ms, status.")
      .def_readonly("references", &Flight::references, "Every reference: t, knots (K, 3).");
  m.def("fly", &FlyPy, py::arg("scenario_or_map"), py::arg("start") = py::none(),
        py::arg("goal") = py::none(), py::arg("route") = py::none(), py::arg("config") = py::none(),
        py::arg("inflate") = py::none(),
        "fly(scenario_or_map, start=None, goal=None, route=None, config=None, inflate=None,\n"
        "    **sections) -> Flight\n\n"
        "Flies the EVA planner in closed loop, as `eva fly`. scenario_or_map: a scenario YAML\n"
        "or map file, or a Map (the same flight). start and goal (m; a scenario file's when\n"
        "not given), or route: an (N, 3) array, a trajectory array, a log file or a CSV of\n"
        "waypoints. config: a planner configuration file. Keyword arguments are its sections,\n"
        "with its key names: mpcc={'use_easa': False}, planner={'profile': 'original'},\n"
        "sensing={'mode': 'range'}, vehicle={'kind': 'quadrotor', 'seed': 3}, flight={...};\n"
        "an unknown key raises with the known ones.");
  m.def("plan_reference", &PlanReferencePy, py::arg("map"), py::arg("start"), py::arg("goal"),
        py::arg("inflate") = py::none(),
        "plan_reference(map, start, goal, inflate=None) -> dict\n\n"
        "The guide path (A*) and the reference trajectory (Low-level MPC) from start to goal,\n"
        "as `eva plan reference`: guide (M, 3), knots (K, 3) every dt_s, duration_s, and\n"
        "summary (its summary.json).");
  m.def("plan_local", &PlanLocalPy, py::arg("map"), py::arg("reference"), py::arg("state"),
        py::arg("theta") = py::none(), py::arg("theta_rate") = py::none(),
        py::arg("reference_dt") = 0.05, py::arg("inflate") = py::none(),
        "plan_local(map, reference, state, theta=None, theta_rate=None, reference_dt=0.05,\n"
        "           inflate=None, **sections) -> dict\n\n"
        "One High-level MPCC solve, as `eva plan local`: from state (p, or p v a: 3 or 9\n"
        "numbers) on reference (plan_reference's dict, or (K, 3) knots every reference_dt s).\n"
        "Without theta the progress starts at the state's projection on the reference. Keyword\n"
        "arguments as fly's. Returns the horizon (t, p, v, a, j, theta, theta_rate, eta,\n"
        "distance) and summary (its summary.json, with theta_initial, theta_rate_initial).");
  m.def("replan", &ReplanPy, py::arg("map"), py::arg("log"), py::arg("route") = "log",
        py::arg("every") = 20, py::arg("closed_loop") = true, py::arg("inflate") = py::none(),
        "replan(map, log, route='log', every=20, closed_loop=True, inflate=None, **sections)\n"
        "    -> dict\n\n"
        "What EVA would have planned on a logged flight, as `eva replan`: open_loop, one dict\n"
        "per every-th logged sample (the plan from the logged state, its horizon and its error\n"
        "against the log), closed_loop, the Flight re-flown along the logged route (route=\n"
        "'log') or to the log's end (route='goal'), and summary (replan.json). map: a map\n"
        "file, scenario or Map; log: a log file or a trajectory array. Keyword arguments as\n"
        "fly's.");
  m.def("ablate", &AblatePy, py::arg("suite"), py::arg("out") = py::none(), py::arg("jobs") = 1,
        py::arg("seeds") = 0, py::arg("variants") = std::vector<std::string>{},
        py::arg("overwrite") = false,
        "ablate(suite, out=None, jobs=1, seeds=0, variants=[], overwrite=False) -> dict\n\n"
        "Flies every scenario x variant x seed of a suite file with `jobs` threads, as\n"
        "`eva ablate`: runs, one dict per flight (run_index, scenario, variant, seed, outcome\n"
        "and the metrics of runs.csv), and, with out, the folder eva ablate writes (table:\n"
        "table.md). seeds=0: the suite's. Results already in out are kept unless overwrite.");
}

void BindLogs(py::module_& m) {
  m.def("read_log", &ReadLogPy, py::arg("path"), py::arg("format") = "auto", py::arg("topic") = "",
        py::arg("frame") = "enu", py::arg("skip_bad_rows") = false, py::arg("keep_invalid") = false,
        "read_log(path, format='auto', topic='', frame='enu', skip_bad_rows=False,\n"
        "         keep_invalid=False) -> (trajectory, metadata)\n\n"
        "A logged flight (eva CSV, TUM, EuRoC, ROS1 bag, ROS 2 bag or MCAP, PX4 ULog,\n"
        "rostopic CSV, OptiTrack Motive CSV) as a structured array t, p, v, a, q, and what\n"
        "was read: compare.json's log object (format, topic, samples, duration_s, bad_rows,\n"
        "duplicate_stamps, unset_samples, invalid_samples, estimator_resets, time_unit,\n"
        "velocity, ...) with the reader's details (rows, message_type, bad_row_messages,\n"
        "velocity_source, has_orientation). topic: a bag's topic or '/tf:PARENT.CHILD', a\n"
        "ULog's 'NAME[:INSTANCE]', a Motive rigid body; frame: 'enu', or 'ned' (PX4's logs)\n"
        "or 'motive' (Motive's axes as exported). A bad row, or a recording cut short, raises\n"
        "eva.Error; with skip_bad_rows they are skipped and counted, as --skip-bad-rows. PX4's\n"
        "estimates marked invalid are left out (invalid_samples) unless keep_invalid; the\n"
        "estimator's resets are in estimator_resets (t_s, axes 'xy', 'z' or 'any', delta_m).\n"
        "What eva warns of on stderr is a UserWarning.");
  m.def(
      "log_info",
      [](const std::string& path, const std::string& format) {
        LogInfo info;
        {
          py::gil_scoped_release release;
          info = ReadLogInfo(path, format);
        }
        return FromJson(LogInfoJson(info));
      },
      py::arg("path"), py::arg("format") = "auto",
      "log_info(path, format='auto') -> dict\n\n"
      "What a log holds, as `eva log info --json` prints it: format, start_s, end_s,\n"
      "duration_s, topics (name, type, count, first_s, last_s, rate_hz), info, tf and, for\n"
      "ULog, dropouts, messages, parameters.");
  m.def(
      "write_log",
      [](const py::array& trajectory, const std::string& path, const std::string& format,
         bool overwrite) {
        WriteTrajectory(path, TrajectoryFromArray(trajectory), format, overwrite);
      },
      py::arg("trajectory"), py::arg("path"), py::arg("format") = "auto",
      py::arg("overwrite") = false,
      "write_log(trajectory, path, format='auto', overwrite=False)\n\n"
      "Writes a trajectory array (eva's dtype, or (N, 4) t, x, y, z) in a log format (csv, tum,\n"
      "bag, mcap; auto: by extension). An existing file is kept unless overwrite.");
  m.def("compare", &ComparePy, py::arg("ref"), py::arg("est"), py::arg("align") = "se3",
        py::arg("max_dt") = 0.01, py::arg("interpolate") = false, py::arg("offset") = 0.0,
        "compare(ref, est, align='se3', max_dt=0.01, interpolate=False, offset=0.0) -> dict\n\n"
        "The error of `est` against `ref` (trajectory arrays), as `eva compare`: compare.json's\n"
        "association, alignment (mode, rotation, translation), position_error_m,\n"
        "speed_error_mps and axis_rmse_m; matched, candidates, largest_dt_s, rotation and\n"
        "translation at the top; and per pair t, errors and error_vectors.");
}

}  // namespace
}  // namespace eva::python

PYBIND11_MODULE(eva, m) {
  using namespace eva::python;
  m.doc() =
      "eva: offline analysis of quadrotor trajectories with the EVA planner (ICRA 2021).\n"
      "Maps, references, flights, logs and comparisons as numpy arrays; the same library as\n"
      "the eva command line. Units: metres, seconds; world frame ENU (z up).";
  static py::exception<eva::Error> eva_error(m, "Error", PyExc_ValueError);
  eva_error.doc() = "An error of eva's (bad input, unreadable file, invalid option): a ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const eva::Error& e) {
      eva_error(e.what());
    }
  });
  BindMap(m);
  BindPlanner(m);
  BindLogs(m);
  m.attr("__version__") = "0.1.0";
}
