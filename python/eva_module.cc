// The Python module `eva`: maps, references, flights, logs and comparisons
// as numpy arrays, thin over the library (pybind11). Errors raise eva.Error,
// a ValueError, with the library's messages; flights release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eva/common/error.h"
#include "eva/eval/open_loop_replan.h"
#include "eva/eval/suite.h"
#include "eva/eval/suite_results.h"
#include "eva/eval/suite_runner.h"
#include "eva/eval/trajectory_comparison.h"
#include "eva/log/log_info_json.h"
#include "eva/log/trajectory_io.h"
#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_generators.h"
#include "eva/map/map_loader.h"
#include "eva/map/scenario.h"
#include "eva/path/route.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_planner.h"
#include "eva/sim/flight.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/flight_summary_json.h"
#include "eva/sim/planner_registry.h"

namespace py = pybind11;

namespace eva::python {
namespace {

// A loaded map: the occupancy grid and its signed distance field.
struct Map {
  OccupancyGrid grid;
  std::unique_ptr<Esdf> esdf;
  MapLoadSummary summary;
  std::optional<Scenario> scenario;
};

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

// A read-only view of a field stored x fastest, indexed [i, j, k].
template <typename T>
py::array GridView(const std::vector<T>& values, const GridSpec& s, py::handle owner) {
  const py::ssize_t item = sizeof(T);
  py::array a(py::dtype::of<T>(), {s.dims.x(), s.dims.y(), s.dims.z()},
              {item, item * s.dims.x(), item * s.dims.x() * s.dims.y()}, values.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::dict ScenarioDict(const Scenario& s) {
  py::dict d;
  d["start"] = Vector3(s.start_m);
  d["goal"] = Vector3(s.goal_m);
  d["name"] = s.name;
  if (s.resolution_m) d["resolution"] = *s.resolution_m;
  if (s.bounds) {
    d["bounds_min"] = Vector3(s.bounds->min());
    d["bounds_max"] = Vector3(s.bounds->max());
  }
  return d;
}

std::shared_ptr<Map> LoadMapPy(const std::string& path, std::optional<double> resolution,
                               double inflate, std::optional<std::vector<double>> bounds,
                               std::optional<double> margin, std::optional<py::array> contain,
                               double max_memory_gb) {
  MapLoadOptions o;
  o.resolution_m = resolution;
  o.inflation_radius_m = inflate;
  if (bounds) {
    if (bounds->size() != 6) throw Error("bounds must be (xmin, ymin, zmin, xmax, ymax, zmax)");
    o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d((*bounds)[0], (*bounds)[1], (*bounds)[2]),
                                   Eigen::Vector3d((*bounds)[3], (*bounds)[4], (*bounds)[5]));
  }
  if (margin) o.margin_m = *margin;
  if (contain) o.contain_points = Points(*contain, "contain");
  o.memory_budget_bytes = max_memory_gb * 1e9;
  std::string error;
  if (!o.IsValid(&error)) throw Error(path + ": " + error);
  auto map = std::make_shared<Map>();
  {
    py::gil_scoped_release release;
    LoadedMap loaded = LoadMap(path, o);
    map->grid = std::move(loaded.grid);
    map->summary = loaded.summary;
    map->scenario = loaded.scenario;
    map->esdf = std::make_unique<Esdf>(Esdf::Compute(map->grid));
  }
  return map;
}

py::tuple QueryPy(const Map& map, const py::array& points_in, bool hessian,
                  const std::string& interp) {
  const std::vector<Eigen::Vector3d> points = Points(points_in, "points");
  const EsdfInterpolator field(*map.esdf, ParseInterpolation(interp));
  const py::ssize_t n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> distance(n), gradient({n, py::ssize_t{3}});
  py::array_t<double> hess =
      hessian ? py::array_t<double>({n, py::ssize_t{3}, py::ssize_t{3}}) : py::array_t<double>();
  double* d = distance.mutable_data();
  double* g = gradient.mutable_data();
  double* h = hessian ? hess.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const DistanceSample s = field.Evaluate(points[i]);
      d[i] = s.distance_m;
      for (int k = 0; k < 3; ++k) g[3 * i + k] = s.gradient[k];
      if (h != nullptr) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) h[9 * i + 3 * r + c] = s.hessian(r, c);
      }
    }
  }
  if (hessian) return py::make_tuple(distance, gradient, hess);
  return py::make_tuple(distance, gradient);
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

py::object ReadLogPy(const std::string& path, const std::string& format, const std::string& topic,
                     const std::string& frame, bool skip_bad_rows, bool keep_invalid) {
  TrajectoryReadOptions o;
  o.format = format;
  o.topic = topic;
  o.frame = frame;
  o.skip_bad_rows = skip_bad_rows;
  o.keep_invalid_estimates = keep_invalid;
  TrajectoryReadSummary summary;
  Trajectory t;
  {
    py::gil_scoped_release release;
    t = ReadTrajectory(path, o, &summary);
  }
  py::dict meta;
  meta["path"] = summary.path;
  meta["format"] = summary.format;
  meta["topic"] = summary.topic;
  meta["message_type"] = summary.message_type;
  meta["frame"] = summary.frame;
  meta["rows"] = summary.rows;
  meta["bad_rows"] = summary.bad_rows;
  meta["bad_row_messages"] = summary.bad_row_messages;
  meta["duplicate_stamps"] = summary.duplicate_stamps;
  meta["unset_samples"] = summary.unset_samples;
  meta["invalid_samples"] = summary.invalid_samples;
  py::list resets;
  for (const EstimatorReset& r : summary.estimator_resets) {
    py::dict reset;
    reset["t_s"] = r.t_s;
    reset["axes"] = r.axes;
    reset["delta_m"] = py::make_tuple(r.delta_m.x(), r.delta_m.y(), r.delta_m.z());
    resets.append(reset);
  }
  meta["estimator_resets"] = resets;
  meta["nanosecond_stamps"] = summary.nanosecond_stamps;
  meta["velocity_source"] = t.velocity_source;
  meta["has_orientation"] = t.has_orientation;
  return py::make_tuple(TrajectoryArray(t), meta);
}

// What a log holds, as `eva log info --json` prints it (LogInfoJson).
py::object LogInfoPy(const std::string& path, const std::string& format) {
  LogInfo info;
  {
    py::gil_scoped_release release;
    info = ReadLogInfo(path, format);
  }
  return py::module_::import("json").attr("loads")(LogInfoJson(info).dump());
}

py::dict StatsDict(const SampleStatistics& s) {
  py::dict d;
  d["count"] = s.count;
  d["rmse"] = s.rmse;
  d["mean"] = s.mean;
  d["median"] = s.median;
  d["std"] = s.std_dev;
  d["min"] = s.min;
  d["max"] = s.max;
  d["p99"] = s.p99;
  return d;
}

py::dict ComparePy(const py::array& ref, const py::array& est, const std::string& align,
                   double max_dt, bool interpolate, double offset) {
  CompareOptions o;
  o.alignment = ParseAlignmentMode(align);
  o.association.max_dt_s = max_dt;
  o.association.interpolate = interpolate;
  o.association.est_time_offset_s = offset;
  std::string error;
  if (!o.association.IsValid(&error)) throw Error(error);
  const Trajectory r = TrajectoryFromArray(ref), e = TrajectoryFromArray(est);
  TrajectoryComparison c;
  {
    py::gil_scoped_release release;
    c = CompareTrajectories(r, e, o);
  }
  py::dict d;
  d["matched"] = c.association.matched();
  d["candidates"] = c.association.candidates;
  d["largest_dt_s"] = c.association.max_abs_dt_s;
  d["alignment"] = AlignmentModeName(o.alignment);
  py::array_t<double> rotation({3, 3});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation.mutable_at(i, j) = c.alignment.rotation(i, j);
  d["rotation"] = rotation;
  d["translation"] = Vector3(c.alignment.translation);
  d["position_error_m"] = StatsDict(c.position);
  d["axis_rmse_m"] = Vector3(c.axis_rmse_m);
  if (c.speed.count > 0) d["speed_error_mps"] = StatsDict(c.speed);
  const py::ssize_t n = c.association.matched();
  py::array_t<double> t(n), err(n), vec({n, py::ssize_t{3}});
  for (py::ssize_t k = 0; k < n; ++k) {
    t.mutable_at(k) = c.association.t_s[k];
    err.mutable_at(k) = c.position_error_m[k];
    for (int a = 0; a < 3; ++a) vec.mutable_at(k, a) = c.error_m[k][a];
  }
  d["t"] = t;
  d["errors"] = err;
  d["error_vectors"] = vec;
  return d;
}

// Planner options as keyword arguments: sections of a configuration file
// (mpcc={"use_easa": False}, vehicle={"kind": "quadrotor"}, ...).
FlightOptions FlightOptionsFrom(const std::optional<std::string>& config, const py::kwargs& kwargs,
                                double inflation_radius_m) {
  const PlannerRegistry registry = PlannerRegistry::BuiltIn();
  std::string profile = config ? FlightConfigProfile(*config) : "default";
  py::dict sections;
  for (const auto& [key, value] : kwargs) sections[key] = value;
  if (sections.contains("planner")) {
    const py::dict planner = py::cast<py::dict>(sections["planner"]);
    if (planner.contains("profile")) profile = py::cast<std::string>(planner["profile"]);
  }
  FlightOptions o = ProfileOptions(profile, registry);
  o.sensing.inflation_radius_m = inflation_radius_m;
  if (config) ApplyFlightConfigFile(*config, &o, /*apply_profile=*/false);
  if (!sections.empty()) {
    // JSON is YAML: the configuration reader checks every key and value.
    const std::string text =
        py::module_::import("json").attr("dumps")(sections).cast<std::string>();
    ApplyFlightConfigText(text, "keyword arguments", &o);
  }
  std::string error;
  if (!o.IsValid(&error) || !registry.Check(o, &error)) throw Error(error);
  return o;
}

py::array PointsArray(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) a.mutable_at(i, k) = points[i][k];
  return a;
}

// summary.json's object (FlightSummaryJson) as a dict.
py::dict FlightSummaryDict(const FlightSummary& s) {
  return py::module_::import("json").attr("loads")(FlightSummaryJson(s).dump());
}

struct Flight {
  py::array trajectory;
  py::dict summary;
  py::list plans, references;
};

// A flight's arrays and summary.
Flight FlightOf(const FlightLog& log) {
  Flight f;
  f.trajectory = TrajectoryArray(log.flown);
  f.summary = FlightSummaryDict(log.summary);
  for (const FlightReference& r : log.references) {
    std::vector<Eigen::Vector3d> knots;
    for (double t = 0.0; t <= r.reference.duration_s() + 1e-9; t += r.reference.dt_s()) {
      knots.push_back(r.reference.Position(t));
    }
    py::dict d;
    d["t"] = r.t_s;
    d["knots"] = PointsArray(knots);
    f.references.append(d);
  }
  for (const FlightPlan& p : log.plans) {
    std::vector<Eigen::Vector3d> knots;
    for (const MpccKnotSample& k : p.knots) knots.push_back(k.position_m);
    py::dict d;
    d["t"] = p.t_s;
    d["knots"] = PointsArray(knots);
    d["solve_ms"] = p.summary.solve_ms;
    d["status"] = LocalPlanStatusName(p.summary.status);
    f.plans.append(d);
  }
  return f;
}

Flight FlyPy(const py::object& where, const py::object& start, const py::object& goal,
             const py::object& route, const std::optional<std::string>& config, double inflate,
             const py::kwargs& kwargs) {
  FlightMission mission;
  std::shared_ptr<Map> map;
  std::string path;
  if (py::isinstance<py::str>(where)) {
    path = py::cast<std::string>(where);
  } else {
    map = py::cast<std::shared_ptr<Map>>(where);
  }
  if (!route.is_none()) {
    if (!start.is_none() || !goal.is_none()) {
      throw Error("route sets the start and the goal (its first and last points)");
    }
    std::vector<Eigen::Vector3d> points;
    if (py::isinstance<py::str>(route)) {
      TrajectoryReadOptions o;
      for (const TrajectorySample& s : ReadTrajectory(py::cast<std::string>(route), o).samples) {
        points.push_back(s.position_m);
      }
    } else {
      const py::array a = py::cast<py::array>(route);
      if (a.dtype().kind() == 'V') {
        for (const TrajectorySample& s : TrajectoryFromArray(a).samples)
          points.push_back(s.position_m);
      } else {
        points = Points(a, "route");
      }
    }
    mission = FlightMission::AlongRoute(Route(points));
  } else if (!start.is_none() && !goal.is_none()) {
    mission = FlightMission::ToGoal(Point(start, "start"), Point(goal, "goal"));
  } else if (!path.empty() && start.is_none() && goal.is_none()) {
    const Scenario scenario = ReadScenario(path);
    mission = FlightMission::ToGoal(scenario.start_m, scenario.goal_m);
  } else {
    throw Error("give a scenario file, or a map with start and goal, or a route");
  }
  FlightOptions options = FlightOptionsFrom(config, kwargs, inflate);
  FlightLog log;
  {
    py::gil_scoped_release release;
    if (!path.empty()) {
      MapLoadOptions load;
      load.inflation_radius_m = 0.0;  // The true map, as eva fly: the planner inflates.
      load.contain_points = mission.route
                                ? mission.route->points()
                                : std::vector<Eigen::Vector3d>{mission.start_m, mission.goal_m};
      const LoadedMap loaded = LoadMap(path, load);
      log = eva::Fly(loaded.grid, mission, options);
    } else {
      log = eva::Fly(map->grid, mission, options);
    }
  }
  return FlightOf(log);
}

py::dict PlanReferencePy(const Map& map, const py::object& start, const py::object& goal) {
  ReferencePlan plan;
  const Eigen::Vector3d s = Point(start, "start"), g = Point(goal, "goal");
  {
    py::gil_scoped_release release;
    plan = PlanReference(*map.esdf, s, g, {});
  }
  if (!plan.ok()) throw Error("no reference: " + plan.astar.message);
  py::dict d;
  d["guide"] = PointsArray(plan.guide.points);
  std::vector<Eigen::Vector3d> knots;
  for (double t = 0.0; t <= plan.reference.duration_s() + 1e-9; t += plan.reference.dt_s()) {
    knots.push_back(plan.reference.Position(t));
  }
  d["knots"] = PointsArray(knots);
  d["dt_s"] = plan.reference.dt_s();
  d["duration_s"] = plan.reference.duration_s();
  return d;
}

// The knots of a reference: plan_reference's dict, or an (K, 3) array.
ReferenceTrajectory ReferenceFrom(const py::object& reference, double dt_s) {
  if (py::isinstance<py::dict>(reference)) {
    const py::dict d = py::cast<py::dict>(reference);
    if (!d.contains("knots") || !d.contains("dt_s")) {
      throw Error("a reference dict needs 'knots' and 'dt_s' (as plan_reference returns)");
    }
    return ReferenceTrajectory(Points(py::cast<py::array>(d["knots"]), "reference knots"),
                               py::cast<double>(d["dt_s"]));
  }
  return ReferenceTrajectory(Points(py::cast<py::array>(reference), "reference"), dt_s);
}

py::dict PlanLocalPy(const Map& map, const py::object& reference_in, const py::object& state_in,
                     std::optional<double> theta, std::optional<double> theta_rate,
                     double reference_dt, const py::kwargs& kwargs) {
  std::vector<double> v;
  try {
    v = py::cast<std::vector<double>>(state_in);
  } catch (const py::cast_error&) {
    throw Error("state must be 3 or 9 numbers: p (m), then v (m/s) and a (m/s^2)");
  }
  if (v.size() != 3 && v.size() != 9) {
    throw Error("state must be 3 or 9 numbers: p (m), then v (m/s) and a (m/s^2)");
  }
  v.resize(9, 0.0);
  for (double x : v) {
    if (!std::isfinite(x)) throw Error("state must be finite (a NaN or infinity was given)");
  }
  if (!std::isfinite(theta.value_or(0.0)) || !std::isfinite(theta_rate.value_or(0.0))) {
    throw Error("theta and theta_rate must be finite");
  }
  const FlightOptions options = FlightOptionsFrom(std::nullopt, kwargs, 0.1);
  const HighLevelMpccOptions& mpcc = options.mpcc;
  const ReferenceTrajectory reference = ReferenceFrom(reference_in, reference_dt);
  MpccState initial;
  initial.position_m = {v[0], v[1], v[2]};
  initial.velocity_mps = {v[3], v[4], v[5]};
  initial.acceleration_mps2 = {v[6], v[7], v[8]};
  if (!map.grid.spec().Contains(initial.position_m)) {
    throw Error("the state's position lies outside the map");
  }
  // As eva plan local: the projection on the reference, and the rate the
  // velocity moves along it there.
  initial.theta_s = theta.value_or(reference.Project(initial.position_m));
  initial.theta_rate = theta_rate.value_or(std::min(
      reference.ProgressRate(initial.theta_s, initial.velocity_mps), mpcc.max_progress_rate));
  const EsdfInterpolator field(*map.esdf, options.reference.interpolation);
  HighLevelMpcc planner(field, reference, mpcc);
  LocalPlanSummary s;
  std::vector<MpccKnotSample> horizon;
  {
    py::gil_scoped_release release;
    s = planner.Solve(initial);
    horizon = planner.Horizon();
  }
  const py::ssize_t n = static_cast<py::ssize_t>(horizon.size());
  py::array_t<double> t(n), theta_out(n), rate(n), eta(n), distance(n);
  std::vector<Eigen::Vector3d> p, vel, acc, jerk;
  for (py::ssize_t i = 0; i < n; ++i) {
    const MpccKnotSample& k = horizon[i];
    t.mutable_at(i) = k.t_s;
    theta_out.mutable_at(i) = k.theta_s;
    rate.mutable_at(i) = k.theta_rate;
    eta.mutable_at(i) = k.eta;
    distance.mutable_at(i) = k.distance_m;
    p.push_back(k.position_m);
    vel.push_back(k.velocity_mps);
    acc.push_back(k.acceleration_mps2);
    jerk.push_back(k.jerk_mps3);
  }
  py::dict plan;
  plan["t"] = t;
  plan["p"] = PointsArray(p);
  plan["v"] = PointsArray(vel);
  plan["a"] = PointsArray(acc);
  plan["j"] = PointsArray(jerk);
  plan["theta"] = theta_out;
  plan["theta_rate"] = rate;
  plan["eta"] = eta;
  plan["distance"] = distance;
  py::dict summary;
  summary["status"] = LocalPlanStatusName(s.status);
  summary["message"] = s.message;
  summary["iterations"] = s.iterations;
  summary["evaluations"] = s.evaluations;
  summary["initial_cost"] = s.initial_cost;
  summary["final_cost"] = s.final_cost;
  py::dict costs;
  for (const TermCost& c : s.costs) costs[py::str(c.name)] = c.cost;
  summary["costs"] = costs;
  summary["solve_ms"] = s.solve_ms;
  summary["theta_initial"] = initial.theta_s;
  summary["theta_rate_initial"] = initial.theta_rate;
  plan["summary"] = summary;
  return plan;
}

py::dict ReplanPy(const std::string& map_path, const py::object& log_in, const std::string& route,
                  int every, bool closed_loop, double inflate, const py::kwargs& kwargs) {
  if (route != "log" && route != "goal") throw Error("route must be 'log' or 'goal'");
  const Trajectory log = py::isinstance<py::str>(log_in)
                             ? ReadTrajectory(py::cast<std::string>(log_in), {})
                             : TrajectoryFromArray(py::cast<py::array>(log_in));
  const bool along_route = route == "log";
  FlightOptions options = FlightOptionsFrom(std::nullopt, kwargs, inflate);
  std::optional<Route> logged_route;
  if (along_route) logged_route.emplace(LoggedRoute(log));
  MapLoadOptions load;
  load.inflation_radius_m = 0.0;  // The true map, as eva replan.
  for (const TrajectorySample& sample : log.samples)
    load.contain_points.push_back(sample.position_m);
  std::vector<OpenLoopSample> samples;
  FlightLog flight;
  {
    py::gil_scoped_release release;
    const LoadedMap map = LoadMap(map_path, load);
    OpenLoopOptions open;
    open.every = every;
    open.planner = options;
    open.along_route = along_route;
    samples = ReplanOpenLoop(map.grid, log, open);
    if (closed_loop) {
      const FlightMission mission = logged_route
                                        ? FlightMission::AlongRoute(*logged_route)
                                        : FlightMission::ToGoal(log.samples.front().position_m,
                                                                log.samples.back().position_m);
      flight = eva::Fly(map.grid, mission, options);
    }
  }
  py::list open_loop;
  for (const OpenLoopSample& o : samples) {
    py::dict d;
    d["t"] = o.t_s;
    d["log_index"] = o.log_index;
    d["ok"] = o.ok;
    d["message"] = o.message;
    d["knots"] = o.compared_knots;
    d["position_rms_m"] = o.position_rms_m;
    d["position_max_m"] = o.position_max_m;
    d["speed_error_mps"] = o.speed_error_mps;
    d["planned_speed_mps"] = o.planned_mean_speed_mps;
    d["logged_speed_mps"] = o.logged_mean_speed_mps;
    d["planned_min_clearance_m"] = o.planned_min_clearance_m;
    d["logged_min_clearance_m"] = o.logged_min_clearance_m;
    d["solve_ms"] = o.solve_ms;
    std::vector<Eigen::Vector3d> p;
    for (const MpccKnotSample& k : o.horizon) p.push_back(k.position_m);
    d["horizon"] = PointsArray(p);
    open_loop.append(d);
  }
  py::dict result;
  result["open_loop"] = open_loop;
  result["closed_loop"] = closed_loop ? py::cast(FlightOf(flight)) : py::none();
  return result;
}

py::dict AblatePy(const std::string& suite_path, const std::optional<std::string>& out, int jobs,
                  int seeds, const std::vector<std::string>& variants, bool overwrite) {
  namespace fs = std::filesystem;
  if (jobs < 1) throw Error("jobs must be at least 1");
  const Suite suite = ReadSuite(suite_path);
  if (out && fs::exists(*out) && !overwrite) {
    for (const std::string& f : SuiteResultFiles()) {
      if (fs::exists(*out + "/" + f)) {
        throw Error(*out + ": already holds results (overwrite=True replaces them)");
      }
    }
  }
  const std::vector<SuiteRun> runs = SuiteRuns(suite, seeds > 0 ? seeds : suite.seeds, variants);
  SuiteRunnerOptions options;
  options.jobs = jobs;
  std::vector<RunRecord> records;
  std::string table;
  {
    py::gil_scoped_release release;
    records = RunSuite(suite, runs, options);
    std::sort(records.begin(), records.end(),
              [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
    if (out) {
      fs::create_directories(*out);
      table = WriteSuiteResults(*out, suite, records);
    }
  }
  py::list rows;
  for (const RunRecord& r : records) {
    py::dict d;
    d["run_index"] = r.run_index;
    d["scenario"] = r.scenario;
    d["variant"] = r.variant;
    d["seed"] = r.seed;
    d["outcome"] = FlightOutcomeName(r.summary.outcome);
    for (const std::string& name : RunMetricNames()) d[py::str(name)] = RunMetric(r, name);
    d["lower_bound_s"] = r.lower_bound_s;
    rows.append(d);
  }
  py::dict result;
  result["runs"] = rows;
  result["table"] = table;
  return result;
}
}  // namespace
}  // namespace eva::python

PYBIND11_MODULE(eva, m) {
  using namespace eva;
  using namespace eva::python;
  m.doc() =
      "eva: offline analysis of quadrotor trajectories with the EVA planner (ICRA 2021).\n"
      "Maps, references, flights, logs and comparisons as numpy arrays; the same library as\n"
      "the eva command line. Units: metres, seconds; world frame ENU (z up).";
  static py::exception<Error> eva_error(m, "Error", PyExc_ValueError);
  eva_error.doc() = "An error of eva's (bad input, unreadable file, invalid option): a ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      eva_error(e.what());
    }
  });

  py::class_<Map, std::shared_ptr<Map>>(m, "Map",
                                        "An occupancy grid and its signed distance field (ESDF).")
      .def_property_readonly(
          "esdf",
          [](py::object self) {
            const Map& map = self.cast<const Map&>();
            return GridView(map.esdf->values(), map.grid.spec(), self);
          },
          "The ESDF (m, float32) at the voxel centres, indexed [i, j, k]: a read-only view, "
          "no copy. Negative inside obstacles.")
      .def_property_readonly(
          "occupancy",
          [](py::object self) {
            const Map& map = self.cast<const Map&>();
            return GridView(map.grid.cells(), map.grid.spec(), self);
          },
          "Occupancy (uint8, 1 occupied), indexed [i, j, k]: a read-only view, no copy.")
      .def_property_readonly(
          "spec", [](const Map& map) { return SpecDict(map.grid.spec()); },
          "origin (min corner, m), resolution (m), dims (voxels along x, y, z).")
      .def_property_readonly(
          "summary",
          [](const Map& map) {
            py::dict d;
            d["path"] = map.summary.path;
            d["format"] = map.summary.format;
            d["points"] = map.summary.points;
            d["bounds_source"] = map.summary.bounds_source;
            d["load_ms"] = map.summary.load_ms;
            return d;
          },
          "What was read: path, format, points, bounds_source, load_ms.")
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
        "A map file (PCD, mesh, OctoMap .bt/.ot, or a scenario YAML) as an occupancy grid\n"
        "inflated by `inflate` m and its ESDF, as `eva map info`. resolution: voxel size (m;\n"
        "default the file's or 0.1); bounds: (xmin, ymin, zmin, xmax, ymax, zmax); without\n"
        "bounds the grid holds the data and the (N, 3) points `contain` with `margin` m around\n"
        "each. Grids needing more than max_memory_gb are refused.");
  m.def(
      "generate_world",
      [](const std::string& kind, uint32_t seed, std::optional<double> density,
         std::optional<std::vector<double>> size) {
        MapGeneratorOptions o;
        o.seed = seed;
        if (density) o.density_per_m2 = *density;
        if (size) {
          if (size->size() != 3) throw Error("size must be (x, y, z) in metres");
          o.size_m = {(*size)[0], (*size)[1], (*size)[2]};
        }
        std::string error;
        const MapKind k = ParseMapKind(kind);
        if (!o.IsValid(k, &error)) throw Error(error);
        const GeneratedMap generated = GenerateMap(k, o, "generated.pcd");
        auto map = std::make_shared<Map>();
        map->grid = GeneratedMapGrid(generated);
        map->esdf = std::make_unique<Esdf>(Esdf::Compute(map->grid));
        map->summary.format = "generated";
        map->scenario = generated.scenario;
        return py::make_tuple(map, ScenarioDict(generated.scenario));
      },
      py::arg("kind"), py::arg("seed") = 1, py::arg("density") = py::none(),
      py::arg("size") = py::none(),
      "generate_world(kind, seed=1, density=None, size=None) -> (Map, scenario)\n\n"
      "One of eva's worlds (kind: forest, gate, ring, gap; as `eva map gen`): the map (not\n"
      "inflated) and its scenario (start, goal, bounds, resolution).");
  m.def("plan_reference", &PlanReferencePy, py::arg("map"), py::arg("start"), py::arg("goal"),
        "plan_reference(map, start, goal) -> dict\n\n"
        "The guide path (A*) and the reference trajectory (Low-level MPC) from start to goal,\n"
        "as `eva plan reference`: guide (M, 3), knots (K, 3) every dt_s, duration_s.");

  m.def("plan_local", &PlanLocalPy, py::arg("map"), py::arg("reference"), py::arg("state"),
        py::arg("theta") = py::none(), py::arg("theta_rate") = py::none(),
        py::arg("reference_dt") = 0.05,
        "plan_local(map, reference, state, theta=None, theta_rate=None, reference_dt=0.05,\n"
        "           **sections) -> dict\n\n"
        "One High-level MPCC solve, as `eva plan local`: from state (p, or p v a: 3 or 9\n"
        "numbers) on reference (plan_reference's dict, or (K, 3) knots every reference_dt s).\n"
        "Without theta the progress starts at the state's projection on the reference. Keyword\n"
        "arguments as fly's (mpcc={...}, planner={'profile': 'original'}). Returns the horizon\n"
        "(t, p, v, a, j, theta, theta_rate, eta, distance) and its summary (status, costs...).");

  m.def("replan", &ReplanPy, py::arg("map"), py::arg("log"), py::arg("route") = "log",
        py::arg("every") = 20, py::arg("closed_loop") = true, py::arg("inflate") = 0.1,
        "replan(map, log, route='log', every=20, closed_loop=True, inflate=0.1, **sections)\n"
        "    -> dict\n\n"
        "What EVA would have planned on a logged flight, as `eva replan`: open_loop, one dict\n"
        "per every-th logged sample (the plan from the logged state, its horizon and its error\n"
        "against the log), and closed_loop, the Flight re-flown along the logged route (route=\n"
        "'log') or to the log's end (route='goal'). map: a map file or scenario; log: a log\n"
        "file or a trajectory array. Keyword arguments as fly's.");

  m.def("ablate", &AblatePy, py::arg("suite"), py::arg("out") = py::none(), py::arg("jobs") = 1,
        py::arg("seeds") = 0, py::arg("variants") = std::vector<std::string>{},
        py::arg("overwrite") = false,
        "ablate(suite, out=None, jobs=1, seeds=0, variants=[], overwrite=False) -> dict\n\n"
        "Flies every scenario x variant x seed of a suite file with `jobs` threads, as\n"
        "`eva ablate`: runs, one dict per flight (run_index, scenario, variant, seed, outcome\n"
        "and the metrics of runs.csv), and, with out, the folder's runs.csv, table.md,\n"
        "table.csv and results.db (table: the markdown). seeds=0: the suite's. Results\n"
        "already in out are kept unless overwrite.");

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
        py::arg("inflate") = 0.1,
        "fly(scenario_or_map, start=None, goal=None, route=None, config=None, inflate=0.1,\n"
        "    **sections) -> Flight\n\n"
        "Flies the EVA planner in closed loop, as `eva fly`. scenario_or_map: a scenario YAML\n"
        "or map file (loaded as eva fly does), or a Map (its grid is the true map). start and\n"
        "goal (m), or route: an (N, 3) array, a trajectory array or a log file. config: a\n"
        "planner configuration file. Keyword arguments are its sections, with its key names:\n"
        "mpcc={'use_easa': False}, planner={'profile': 'original'}, sensing={'mode': 'range'},\n"
        "vehicle={'kind': 'quadrotor', 'seed': 3}, flight={...}; an unknown key raises with the\n"
        "known ones. The GIL is released while flying.");
  m.def("read_log", &ReadLogPy, py::arg("path"), py::arg("format") = "auto", py::arg("topic") = "",
        py::arg("frame") = "enu", py::arg("skip_bad_rows") = false, py::arg("keep_invalid") = false,
        "read_log(path, format='auto', topic='', frame='enu', skip_bad_rows=False,\n"
        "         keep_invalid=False) -> (trajectory, metadata)\n\n"
        "A logged flight (eva CSV, TUM, EuRoC, ROS1 bag, ROS 2 bag or MCAP, PX4 ULog,\n"
        "rostopic CSV, OptiTrack Motive CSV) as a structured array t, p, v, a, q, and\n"
        "what was read (format, topic, rows, bad_rows, bad_row_messages, ...). topic: a\n"
        "bag's topic or '/tf:PARENT.CHILD', a ULog's 'NAME[:INSTANCE]', a Motive rigid\n"
        "body; frame: 'enu', or 'ned' (PX4's logs) or 'motive' (Motive's axes as\n"
        "exported). A bad row, or a recording cut short, raises eva.Error; with\n"
        "skip_bad_rows they are skipped and counted (of a recording cut short, what it\n"
        "holds before the cut is read), as eva's --skip-bad-rows. PX4's estimates marked\n"
        "invalid (xy_valid or z_valid false) are left out and counted (invalid_samples)\n"
        "unless keep_invalid, as --keep-invalid; the estimator's position resets are in\n"
        "estimator_resets (t_s, axes 'xy', 'z' or 'any', delta_m), the jumps left as logged.");
  m.def("log_info", &LogInfoPy, py::arg("path"), py::arg("format") = "auto",
        "log_info(path, format='auto') -> dict\n\n"
        "What a log holds, as `eva log info --json` prints it: format, start_s, end_s,\n"
        "duration_s, topics (name, type, count, first_s, last_s, rate_hz), info (a ULog's\n"
        "info messages; a bag's truncated, compression), tf (a bag's transforms, each with\n"
        "the topic read_log takes for it) and, for ULog, dropouts, messages, parameters.\n"
        "A recording cut short is read up to the cut, as the CLI reads it.");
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
        "The error of `est` against `ref` (trajectory arrays), as `eva compare`'s compare.json:\n"
        "matched pairs, the alignment (none, origin, se3, posyaw), position_error_m and\n"
        "speed_error_mps statistics, axis_rmse_m, and per pair t, errors and error_vectors.");
  m.attr("__version__") = "0.1.0";
}
