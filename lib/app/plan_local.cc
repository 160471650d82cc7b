#include "eva/app/plan_local.h"

#include <algorithm>
#include <sstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/sim/flight_config.h"

namespace eva {
namespace {

// The largest ratio of the plan's speed, acceleration and jerk to their
// limits (per axis with per_axis_limits).
double LimitRatio(const std::vector<MpccKnotSample>& horizon, const HighLevelMpccOptions& o) {
  const auto size = [&](const Eigen::Vector3d& v) {
    return o.per_axis_limits ? v.cwiseAbs().maxCoeff() : v.norm();
  };
  double ratio = 0.0;
  for (const auto& k : horizon) {
    ratio = std::max({ratio, size(k.velocity_mps) / o.max_speed_mps,
                      size(k.acceleration_mps2) / o.max_acceleration_mps2,
                      size(k.jerk_mps3) / o.max_jerk_mps3});
  }
  return ratio;
}

}  // namespace

LocalPlanReport PlanLocal(const LocalPlanRequest& request) {
  const MpccState& state = request.state;
  if (!state.position_m.allFinite() || !state.velocity_mps.allFinite() ||
      !state.acceleration_mps2.allFinite() || !std::isfinite(request.theta_s.value_or(0.0)) ||
      !std::isfinite(request.theta_rate.value_or(0.0))) {
    throw Error("the state, theta and theta rate must be finite numbers");
  }
  const HighLevelMpccOptions& mpcc = request.options.mpcc;
  std::string error;
  if (!mpcc.IsValid(&error)) throw Error(error);
  const ReferenceTrajectory& reference = request.reference;
  MpccState initial = state;
  initial.theta_s = request.theta_s.value_or(reference.Project(initial.position_m));
  initial.theta_rate = request.theta_rate.value_or(std::min(
      reference.ProgressRate(initial.theta_s, initial.velocity_mps), mpcc.max_progress_rate));
  std::vector<Eigen::Vector3d> contain = reference.knots();
  contain.push_back(initial.position_m);
  LocalPlanReport r(request.map.Resolve(contain), initial);
  r.theta_given = request.theta_s.has_value();
  r.theta_rate_given = request.theta_rate.has_value();
  r.options = request.options;
  r.reference_name = request.reference_name;
  if (!r.map.spec().Contains(initial.position_m)) {
    throw Error("the state's position lies outside the map");
  }
  const EsdfInterpolator field(r.map.field(), r.options.reference.interpolation);
  HighLevelMpcc planner(field, reference, mpcc);
  r.summary = planner.Solve(initial);
  r.horizon = planner.Horizon();
  r.min_distance_m = 1e9;
  for (const auto& k : r.horizon) {
    r.min_distance_m = std::min(r.min_distance_m, k.distance_m);
    r.max_speed_mps = std::max(r.max_speed_mps, k.velocity_mps.norm());
  }
  r.max_limit_ratio = LimitRatio(r.horizon, mpcc);
  return r;
}

nlohmann::json LocalPlanReport::Json() const {
  const HighLevelMpccOptions& mpcc = options.mpcc;
  const LocalPlanSummary& s = summary;
  nlohmann::json j;
  j["map"] = map.summary().path;
  j["reference"] = reference_name;
  j["profile"] = options.profile;
  j["overridden"] = OverriddenProfileOptions(options);
  j["easa"] = mpcc.use_easa;
  j["horizon"] = mpcc.horizon;
  j["dt_s"] = mpcc.dt_s;
  j["iterations"] = s.iterations;
  j["evaluations"] = s.evaluations;
  j["initial_cost"] = s.initial_cost;
  j["final_cost"] = s.final_cost;
  for (const TermCost& c : s.costs) j["costs"][c.name] = c.cost;
  j["status"] = LocalPlanStatusName(s.status);
  j["message"] = s.message;
  j["iteration_limit"] = s.status == LocalPlanStatus::kIterationLimit;
  j["solve_ms"] = s.solve_ms;
  j["theta"] = {{"initial", initial.theta_s},
                {"initial_source", theta_given ? "given" : "projection"},
                {"initial_rate", initial.theta_rate},
                {"initial_rate_source", theta_rate_given ? "given" : "reference speed"},
                {"final", horizon.empty() ? initial.theta_s : horizon.back().theta_s}};
  j["min_distance_m"] = min_distance_m;
  j["max_speed_mps"] = max_speed_mps;
  j["usable"] = {{"usable", Usable()},
                 {"collision_free", CollisionFree()},
                 {"within_limits", WithinLimits()},
                 {"max_limit_ratio", max_limit_ratio},
                 {"limit_tolerance", kLimitTolerance}};
  return j;
}

std::string LocalPlanReport::HorizonCsv() const {
  std::ostringstream s;
  s.precision(9);
  s << "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,theta,theta_rate,eta,distance\n";
  for (const auto& k : horizon) {
    s << k.t_s;
    for (const Eigen::Vector3d* v :
         {&k.position_m, &k.velocity_mps, &k.acceleration_mps2, &k.jerk_mps3}) {
      s << "," << v->x() << "," << v->y() << "," << v->z();
    }
    s << "," << k.theta_s << "," << k.theta_rate << "," << k.eta << "," << k.distance_m << "\n";
  }
  return s.str();
}

std::string LocalPlanReport::Text() const {
  std::ostringstream s;
  s << "High-level MPCC: " << summary.BriefReport() << "\n";
  s << "progress " << initial.theta_s << " s ("
    << (theta_given ? "given" : "the state's projection on the reference") << ") -> "
    << (horizon.empty() ? initial.theta_s : horizon.back().theta_s) << " s\n";
  if (summary.status == LocalPlanStatus::kIterationLimit) {
    s << "warning: the solve stopped at its limit before converging (" << summary.message << ", "
      << summary.iterations << " iterations)\n";
  }
  if (!CollisionFree()) {
    s << "the plan is not usable: it enters an obstacle (ESDF " << min_distance_m << " m)\n";
  } else if (!WithinLimits()) {
    s << "the plan is not usable: it exceeds a limit by " << 100.0 * (max_limit_ratio - 1.0)
      << " % (tolerance " << 100.0 * kLimitTolerance << " %)\n";
  }
  return s.str();
}

std::vector<std::string> LocalPlanFileNames() { return {"horizon.csv", "summary.json"}; }

void WriteLocalPlanDirectory(const std::string& dir, const LocalPlanReport& report,
                             bool overwrite) {
  CreateOutputDirectory(dir);
  WriteFileAtomically(dir + "/horizon.csv", overwrite, report.HorizonCsv());
  WriteFileAtomically(dir + "/summary.json", overwrite, report.Json().dump(2) + "\n");
}

}  // namespace eva
