#include "use_case_bindings.h"

#include <pybind11/stl.h>

#include <cmath>

#include "eva/app/ablate.h"
#include "eva/app/compare.h"
#include "eva/app/flight_options.h"
#include "eva/app/fly.h"
#include "eva/app/log_reading.h"
#include "eva/app/plan_local.h"
#include "eva/app/plan_reference.h"
#include "eva/app/replan.h"
#include "eva/common/error.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_generators.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/flight_summary_json.h"
#include "numpy_arrays.h"

namespace eva::python {
namespace {

py::array_t<double> Array(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

// A map argument: a file, loaded for the use case with inflate m of
// inflation (default 0.1), or a Map, whose own inflation an `inflate`
// given must equal.
MapSource SourceOf(const py::object& where, const std::optional<double>& inflate) {
  MapSource source;
  if (py::isinstance<py::str>(where)) {
    source.path = py::cast<std::string>(where);
    source.options.inflation_radius_m = inflate.value_or(0.1);
    return source;
  }
  source.map = py::cast<Map>(where);
  if (inflate && *inflate != source.map->inflation_radius_m()) {
    throw Error(
        "the Map was loaded with inflate=" + std::to_string(source.map->inflation_radius_m()) +
        "; load it with inflate=" + std::to_string(*inflate) + ", or give its file");
  }
  return source;
}

// The profile (planner={'profile': ...}, else the configuration's), the
// map's inflation, the configuration file, then the keyword arguments as
// its sections (JSON is YAML: the configuration reader checks every key).
FlightOptions OptionsOf(const std::optional<std::string>& config, const py::kwargs& kwargs,
                        double inflation_radius_m) {
  py::dict sections;
  for (const auto& [key, value] : kwargs) sections[key] = value;
  std::string profile;
  if (sections.contains("planner")) {
    const py::dict planner = py::cast<py::dict>(sections["planner"]);
    if (planner.contains("profile")) profile = py::cast<std::string>(planner["profile"]);
  }
  FlightOptions o = ProfileAndConfigOptions(profile, config.value_or(""), inflation_radius_m);
  if (!sections.empty()) {
    const std::string text =
        py::module_::import("json").attr("dumps")(sections).cast<std::string>();
    ApplyFlightConfigText(text, "keyword arguments", &o);
  }
  CheckFlightOptions(o);
  return o;
}

void Warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
}

// A log argument: a file (any format) or a trajectory array.
LogRead LogOf(const py::object& log) {
  if (py::isinstance<py::str>(log)) {
    LogRead read = ReadLog(py::cast<std::string>(log));
    Warn(read.warnings);
    return read;
  }
  LogRead read;
  read.trajectory = TrajectoryFromArray(py::cast<py::array>(log));
  read.summary.format = "array";
  read.summary.rows = static_cast<int64_t>(read.trajectory.size());
  return read;
}

// The knots of a reference: plan_reference's dict, or an (K, 3) array.
ReferenceTrajectory ReferenceOf(const py::object& reference, double dt_s) {
  if (!py::isinstance<py::dict>(reference)) {
    return ReferenceTrajectory(Points(py::cast<py::array>(reference), "reference"), dt_s);
  }
  const py::dict d = py::cast<py::dict>(reference);
  if (!d.contains("knots") || !d.contains("dt_s")) {
    throw Error("a reference dict needs 'knots' and 'dt_s' (as plan_reference returns)");
  }
  return ReferenceTrajectory(Points(py::cast<py::array>(d["knots"]), "reference knots"),
                             py::cast<double>(d["dt_s"]));
}

py::dict OpenLoopDict(const OpenLoopSample& o) {
  std::vector<Eigen::Vector3d> horizon;
  for (const MpccKnotSample& k : o.horizon) horizon.push_back(k.position_m);
  return py::dict(py::arg("t") = o.t_s, py::arg("log_index") = o.log_index, py::arg("ok") = o.ok,
                  py::arg("message") = o.message, py::arg("knots") = o.compared_knots,
                  py::arg("position_rms_m") = o.position_rms_m,
                  py::arg("position_max_m") = o.position_max_m,
                  py::arg("speed_error_mps") = o.speed_error_mps,
                  py::arg("planned_speed_mps") = o.planned_mean_speed_mps,
                  py::arg("logged_speed_mps") = o.logged_mean_speed_mps,
                  py::arg("planned_min_clearance_m") = o.planned_min_clearance_m,
                  py::arg("logged_min_clearance_m") = o.logged_min_clearance_m,
                  py::arg("solve_ms") = o.solve_ms, py::arg("horizon") = PointsArray(horizon));
}

}  // namespace

Flight FlightOf(const FlightLog& log) {
  Flight f;
  f.trajectory = TrajectoryArray(log.flown);
  f.summary = FromJson(FlightSummaryJson(log.summary));
  for (const FlightReference& r : log.references) {
    std::vector<Eigen::Vector3d> knots;
    for (double t = 0.0; t <= r.reference.duration_s() + 1e-9; t += r.reference.dt_s()) {
      knots.push_back(r.reference.Position(t));
    }
    f.references.append(py::dict(py::arg("t") = r.t_s, py::arg("knots") = PointsArray(knots)));
  }
  for (const FlightPlan& p : log.plans) {
    std::vector<Eigen::Vector3d> knots;
    for (const MpccKnotSample& k : p.knots) knots.push_back(k.position_m);
    f.plans.append(py::dict(py::arg("t") = p.t_s, py::arg("knots") = PointsArray(knots),
                            py::arg("solve_ms") = p.summary.solve_ms,
                            py::arg("status") = LocalPlanStatusName(p.summary.status)));
  }
  return f;
}

Map LoadMapPy(const std::string& path, std::optional<double> resolution, double inflate,
              std::optional<std::vector<double>> bounds, std::optional<double> margin,
              std::optional<py::array> contain, double max_memory_gb) {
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
  const py::gil_scoped_release release;
  return Map::Load(path, o);
}

py::tuple GenerateWorldPy(const std::string& kind, uint32_t seed, std::optional<double> density,
                          std::optional<std::vector<double>> size, double inflate) {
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
  MapLoadSummary summary;
  summary.format = "generated";
  const Scenario& s = generated.scenario;
  py::dict scenario(py::arg("start") = Vector3(s.start_m), py::arg("goal") = Vector3(s.goal_m),
                    py::arg("name") = s.name, py::arg("resolution") = *s.resolution_m,
                    py::arg("bounds_min") = Vector3(s.bounds->min()),
                    py::arg("bounds_max") = Vector3(s.bounds->max()));
  return py::make_tuple(Map(GeneratedMapGrid(generated, 0.0), inflate, summary, s), scenario);
}

py::tuple QueryPy(const Map& map, const py::array& points_in, bool hessian,
                  const std::string& interp) {
  const std::vector<Eigen::Vector3d> points = Points(points_in, "points");
  const Interpolation interpolation = ParseInterpolation(interp);
  const py::ssize_t n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> distance(n), gradient({n, py::ssize_t{3}});
  py::array_t<double> hess =
      hessian ? py::array_t<double>({n, py::ssize_t{3}, py::ssize_t{3}}) : py::array_t<double>();
  double *d = distance.mutable_data(), *g = gradient.mutable_data();
  double* h = hessian ? hess.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;
    const EsdfInterpolator field(map.field(), interpolation);
    for (py::ssize_t i = 0; i < n; ++i) {
      const DistanceSample s = field.Evaluate(points[i]);
      d[i] = s.distance_m;
      for (int k = 0; k < 3; ++k) g[3 * i + k] = s.gradient[k];
      for (int r = 0; h != nullptr && r < 3; ++r) {
        for (int c = 0; c < 3; ++c) h[9 * i + 3 * r + c] = s.hessian(r, c);
      }
    }
  }
  if (hessian) return py::make_tuple(distance, gradient, hess);
  return py::make_tuple(distance, gradient);
}

Flight FlyPy(const py::object& where, const py::object& start, const py::object& goal,
             const py::object& route, const std::optional<std::string>& config,
             std::optional<double> inflate, const py::kwargs& kwargs) {
  FlightRequest r;
  r.map = SourceOf(where, inflate);
  if (!start.is_none()) r.start_m = Point(start, "start");
  if (!goal.is_none()) r.goal_m = Point(goal, "goal");
  if (py::isinstance<py::str>(route)) {
    r.route = ReadRouteFile(py::cast<std::string>(route), {});
  } else if (!route.is_none()) {
    const py::array a = py::cast<py::array>(route);
    std::vector<Eigen::Vector3d> points;
    if (a.dtype().kind() == 'V') {
      for (const TrajectorySample& s : TrajectoryFromArray(a).samples)
        points.push_back(s.position_m);
    } else {
      points = Points(a, "route");
    }
    r.route = RouteFile{"", Route(points), "points", static_cast<int64_t>(points.size())};
  }
  r.options = OptionsOf(config, kwargs, r.map.inflation_radius_m());
  const FlightReport report = [&] {
    py::gil_scoped_release release;
    return Fly(r);
  }();
  return FlightOf(report.log);
}

py::dict PlanReferencePy(const py::object& where, const py::object& start, const py::object& goal,
                         std::optional<double> inflate) {
  ReferenceRequest r;
  r.map = SourceOf(where, inflate);
  r.start_m = Point(start, "start");
  r.goal_m = Point(goal, "goal");
  ReferenceReport report = [&] {
    py::gil_scoped_release release;
    return PlanReferenceOnMap(r);
  }();
  if (!report.ok()) throw Error("no reference: " + report.plan.astar.message);
  const ReferenceTrajectory& reference = report.plan.reference;
  std::vector<Eigen::Vector3d> knots;
  for (double t = 0.0; t <= reference.duration_s() + 1e-9; t += reference.dt_s()) {
    knots.push_back(reference.Position(t));
  }
  return py::dict(py::arg("guide") = PointsArray(report.plan.guide.points),
                  py::arg("knots") = PointsArray(knots), py::arg("dt_s") = reference.dt_s(),
                  py::arg("duration_s") = reference.duration_s(),
                  py::arg("summary") = FromJson(report.Json()));
}

py::dict PlanLocalPy(const py::object& where, const py::object& reference, const py::object& state,
                     std::optional<double> theta, std::optional<double> theta_rate,
                     double reference_dt, std::optional<double> inflate, const py::kwargs& kwargs) {
  std::vector<double> v;
  const char* shape = "state must be 3 or 9 numbers: p (m), then v (m/s) and a (m/s^2)";
  try {
    v = py::cast<std::vector<double>>(state);
  } catch (const py::cast_error&) {
    throw Error(shape);
  }
  if (v.size() != 3 && v.size() != 9) throw Error(shape);
  v.resize(9, 0.0);
  for (double x : v) {
    if (!std::isfinite(x)) throw Error("state must be finite (a NaN or infinity was given)");
  }
  LocalPlanRequest r;
  r.map = SourceOf(where, inflate);
  r.state.position_m = {v[0], v[1], v[2]};
  r.state.velocity_mps = {v[3], v[4], v[5]};
  r.state.acceleration_mps2 = {v[6], v[7], v[8]};
  r.theta_s = theta;
  r.theta_rate = theta_rate;
  r.options = OptionsOf(std::nullopt, kwargs, r.map.inflation_radius_m());
  r.reference = ReferenceOf(reference, reference_dt);
  const LocalPlanReport report = [&] {
    py::gil_scoped_release release;
    return PlanLocal(r);
  }();
  std::vector<double> t, theta_out, rate, eta, distance;
  std::vector<Eigen::Vector3d> p, vel, acc, jerk;
  for (const MpccKnotSample& k : report.horizon) {
    t.push_back(k.t_s);
    theta_out.push_back(k.theta_s);
    rate.push_back(k.theta_rate);
    eta.push_back(k.eta);
    distance.push_back(k.distance_m);
    p.push_back(k.position_m);
    vel.push_back(k.velocity_mps);
    acc.push_back(k.acceleration_mps2);
    jerk.push_back(k.jerk_mps3);
  }
  py::dict plan(py::arg("t") = Array(t), py::arg("theta") = Array(theta_out),
                py::arg("theta_rate") = Array(rate), py::arg("eta") = Array(eta),
                py::arg("distance") = Array(distance));
  plan["p"] = PointsArray(p);
  plan["v"] = PointsArray(vel);
  plan["a"] = PointsArray(acc);
  plan["j"] = PointsArray(jerk);
  nlohmann::json summary = report.Json();
  summary["theta_initial"] = report.initial.theta_s;
  summary["theta_rate_initial"] = report.initial.theta_rate;
  plan["summary"] = FromJson(summary);
  return plan;
}

py::dict ReplanPy(const py::object& where, const py::object& log, const std::string& route,
                  int every, bool closed_loop, std::optional<double> inflate,
                  const py::kwargs& kwargs) {
  if (route != "log" && route != "goal") throw Error("route must be 'log' or 'goal'");
  ReplanRequest r;
  r.map = SourceOf(where, inflate);
  r.along_route = route == "log";
  r.every = every;
  r.closed_loop = closed_loop;
  r.options = OptionsOf(std::nullopt, kwargs, r.map.inflation_radius_m());
  r.log = LogOf(log);
  r.log_path = r.log->summary.path;
  const ReplanReport report = [&] {
    py::gil_scoped_release release;
    return ReplanLog(r);
  }();
  py::list open_loop;
  for (const OpenLoopSample& o : report.open_loop) open_loop.append(OpenLoopDict(o));
  return py::dict(
      py::arg("open_loop") = open_loop,
      py::arg("closed_loop") = report.refly ? py::cast(FlightOf(*report.refly)) : py::none(),
      py::arg("summary") = FromJson(report.json));
}

py::dict AblatePy(const std::string& suite, const std::optional<std::string>& out, int jobs,
                  int seeds, const std::vector<std::string>& variants, bool overwrite) {
  AblateRequest r;
  r.suite_path = suite;
  r.out = out.value_or("");
  r.jobs = jobs;
  r.seeds = seeds;
  r.variants = variants;
  r.force = overwrite;
  r.resume = false;
  r.force_option = "overwrite=True";
  const AblateReport report = [&] {
    py::gil_scoped_release release;
    return Ablate(r);
  }();
  py::list rows;
  for (const RunRecord& run : report.records) {
    py::dict d(py::arg("run_index") = run.run_index, py::arg("scenario") = run.scenario,
               py::arg("variant") = run.variant, py::arg("seed") = run.seed,
               py::arg("outcome") = FlightOutcomeName(run.summary.outcome));
    for (const std::string& name : RunMetricNames()) d[py::str(name)] = RunMetric(run, name);
    d["lower_bound_s"] = run.lower_bound_s;
    rows.append(d);
  }
  return py::dict(py::arg("runs") = rows, py::arg("table") = report.table);
}

py::tuple ReadLogPy(const std::string& path, const std::string& format, const std::string& topic,
                    const std::string& frame, bool skip_bad_rows, bool keep_invalid) {
  TrajectoryReadOptions o;
  o.format = format;
  o.topic = topic;
  o.frame = frame;
  o.skip_bad_rows = skip_bad_rows;
  o.keep_invalid_estimates = keep_invalid;
  const LogRead read = [&] {
    py::gil_scoped_release release;
    return ReadLog(path, o);
  }();
  Warn(read.warnings);
  return py::make_tuple(TrajectoryArray(read.trajectory), FromJson(read.DetailJson()));
}

py::dict ComparePy(const py::array& ref, const py::array& est, const std::string& align,
                   double max_dt, bool interpolate, double offset) {
  CompareOptions o;
  o.alignment = ParseAlignmentMode(align);
  o.association.max_dt_s = max_dt;
  o.association.interpolate = interpolate;
  o.association.est_time_offset_s = offset;
  LogRead r, e;
  r.trajectory = TrajectoryFromArray(ref);
  e.trajectory = TrajectoryFromArray(est);
  const CompareReport report = [&] {
    py::gil_scoped_release release;
    return Compare(std::move(r), std::move(e), o);
  }();
  const TrajectoryComparison& c = report.comparison;
  const nlohmann::json j = report.Json();
  py::dict d = FromJson(j);
  d["matched"] = c.association.matched();
  d["candidates"] = c.association.candidates;
  d["largest_dt_s"] = c.association.max_abs_dt_s;
  py::array_t<double> rotation({3, 3});
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) rotation.mutable_at(i, k) = c.alignment.rotation(i, k);
  d["rotation"] = rotation;
  d["translation"] = Vector3(c.alignment.translation);
  d["t"] = Array(c.association.t_s);
  d["errors"] = Array(c.position_error_m);
  d["error_vectors"] = PointsArray(c.error_m);
  return d;
}

}  // namespace eva::python
