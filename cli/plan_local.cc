// eva plan local: one High-level MPCC solve from a state on a reference.
//   eva plan local --map MAP --reference reference.csv --state "px py pz vx vy vz ax ay az"
//                  [--theta T] [--theta-rate R] [--no-easa] --out DIR
// Without --theta the progress starts at the state's projection on the
// reference (the nearest point; ties: the first along it), without
// --theta-rate at the rate the state's velocity moves along the reference
// there (as the closed loop starts a reference). Writes DIR/horizon.csv (t,
// p, v, a, j, theta, theta rate, eta, ESDF) and DIR/summary.json. Exit 0
// when the plan is usable: every knot outside the (inflated) obstacles and
// its speed, acceleration and jerk within the limits up to
// kLimitTolerance; 1 otherwise (the files are written either way).
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/planner_registry.h"
#include "map_options.h"
#include "points_csv.h"

namespace eva::cli {
namespace {

// A plan within this fraction above a limit is within it: the limits are
// penalties (mpcc_residuals.h), which leave small excesses.
constexpr double kLimitTolerance = 0.05;

struct LocalArguments {
  MapArguments map;
  std::string reference;
  double reference_dt_s = 0.05;
  std::vector<double> state;
  std::optional<double> theta_s, theta_rate;
  bool no_easa = false;
  std::string profile = "default";
  std::optional<double> max_speed_mps, max_acceleration_mps2, max_jerk_mps3;
  bool per_axis_limits = false;
  std::optional<std::string> interpolation;
  std::string out;
  bool force = false;
};

std::string HorizonCsv(const std::vector<MpccKnotSample>& knots) {
  std::ostringstream s;
  s.precision(9);
  s << "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,theta,theta_rate,eta,distance\n";
  for (const auto& k : knots) {
    s << k.t_s;
    for (const Eigen::Vector3d* v :
         {&k.position_m, &k.velocity_mps, &k.acceleration_mps2, &k.jerk_mps3}) {
      s << "," << v->x() << "," << v->y() << "," << v->z();
    }
    s << "," << k.theta_s << "," << k.theta_rate << "," << k.eta << "," << k.distance_m << "\n";
  }
  return s.str();
}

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

int Run(LocalArguments args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  if (args.state.size() != 9) throw Error("--state takes 9 numbers: px py pz vx vy vz ax ay az");
  MpccState initial;
  initial.position_m = {args.state[0], args.state[1], args.state[2]};
  initial.velocity_mps = {args.state[3], args.state[4], args.state[5]};
  initial.acceleration_mps2 = {args.state[6], args.state[7], args.state[8]};
  if (!initial.position_m.allFinite() || !initial.velocity_mps.allFinite() ||
      !initial.acceleration_mps2.allFinite() || !std::isfinite(args.theta_s.value_or(0.0)) ||
      !std::isfinite(args.theta_rate.value_or(0.0))) {
    throw Error("--state, --theta and --theta-rate must be finite numbers");
  }
  // The profile's options, then the ones given.
  FlightOptions options = ProfileOptions(args.profile);
  HighLevelMpccOptions& mpcc = options.mpcc;
  if (args.no_easa) mpcc.use_easa = false;
  if (args.max_speed_mps) mpcc.max_speed_mps = *args.max_speed_mps;
  if (args.max_acceleration_mps2) mpcc.max_acceleration_mps2 = *args.max_acceleration_mps2;
  if (args.max_jerk_mps3) mpcc.max_jerk_mps3 = *args.max_jerk_mps3;
  if (args.per_axis_limits) mpcc.per_axis_limits = true;
  if (args.interpolation) options.reference.interpolation = ParseInterpolation(*args.interpolation);
  std::string error;
  if (!mpcc.IsValid(&error)) throw Error(error);
  const ReferenceTrajectory reference(ReadPointsCsv(args.reference), args.reference_dt_s);
  initial.theta_s = args.theta_s.value_or(reference.Project(initial.position_m));
  initial.theta_rate = args.theta_rate.value_or(std::min(
      reference.ProgressRate(initial.theta_s, initial.velocity_mps), mpcc.max_progress_rate));
  CheckOutputDirectory(args.out, {"horizon.csv", "summary.json"}, args.force);

  std::vector<Eigen::Vector3d> contain = reference.knots();
  contain.push_back(initial.position_m);
  const MapWithField m = LoadMapWithField(args.map, contain);
  if (!m.esdf.spec().Contains(initial.position_m))
    throw Error("the state's position lies outside the map");
  const EsdfInterpolator field(m.esdf, options.reference.interpolation);
  HighLevelMpcc planner(field, reference, mpcc);
  const LocalPlanSummary s = planner.Solve(initial);
  const std::vector<MpccKnotSample> horizon = planner.Horizon();

  nlohmann::json j;
  j["map"] = m.map.summary.path;
  j["reference"] = args.reference;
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
  const bool iteration_limit = s.status == LocalPlanStatus::kIterationLimit;
  j["iteration_limit"] = iteration_limit;
  j["solve_ms"] = s.solve_ms;
  j["theta"] = {{"initial", initial.theta_s},
                {"initial_source", args.theta_s ? "given" : "projection"},
                {"initial_rate", initial.theta_rate},
                {"initial_rate_source", args.theta_rate ? "given" : "reference speed"},
                {"final", horizon.empty() ? initial.theta_s : horizon.back().theta_s}};
  double min_distance = 1e9, max_speed = 0.0;
  for (const auto& k : horizon) {
    min_distance = std::min(min_distance, k.distance_m);
    max_speed = std::max(max_speed, k.velocity_mps.norm());
  }
  j["min_distance_m"] = min_distance;
  j["max_speed_mps"] = max_speed;
  const double limit_ratio = LimitRatio(horizon, mpcc);
  const bool collision_free = min_distance >= 0.0;
  const bool within_limits = limit_ratio <= 1.0 + kLimitTolerance;
  j["usable"] = {{"usable", collision_free && within_limits},
                 {"collision_free", collision_free},
                 {"within_limits", within_limits},
                 {"max_limit_ratio", limit_ratio},
                 {"limit_tolerance", kLimitTolerance}};
  CreateOutputDirectory(args.out);
  WriteFileAtomically(args.out + "/horizon.csv", args.force, HorizonCsv(horizon));
  WriteFileAtomically(args.out + "/summary.json", args.force, j.dump(2) + "\n");
  std::cerr << "eva: High-level MPCC: " << s.BriefReport() << "\n";
  std::cerr << "eva: progress " << initial.theta_s << " s ("
            << (args.theta_s ? "given" : "the state's projection on the reference") << ") -> "
            << j["theta"]["final"].get<double>() << " s\n";
  if (iteration_limit) {
    std::cerr << "eva: warning: the solve stopped at its limit before converging (" << s.message
              << ", " << s.iterations << " iterations)\n";
  }
  std::cerr << "eva: wrote " << args.out << "/\n";
  if (!collision_free) {
    std::cerr << "eva: the plan is not usable: it enters an obstacle (ESDF " << min_distance
              << " m)\n";
  } else if (!within_limits) {
    std::cerr << "eva: the plan is not usable: it exceeds a limit by "
              << 100.0 * (limit_ratio - 1.0) << " % (tolerance " << 100.0 * kLimitTolerance
              << " %)\n";
  }
  return collision_free && within_limits ? 0 : 1;
}

}  // namespace

void AddPlanLocal(CLI::App* parent, int* exit_code) {
  auto* cmd = parent->add_subcommand("local", "One High-level MPCC solve (EASA) on a reference");
  auto args = std::make_shared<LocalArguments>();
  args->map.Register(cmd, /*positional=*/false);
  cmd->add_option(
         "--reference", args->reference,
         "Reference CSV with x,y,z columns, one knot per dt (eva plan reference writes one)")
      ->required();
  cmd->add_option("--reference-dt", args->reference_dt_s, "Time between reference knots (s)")
      ->capture_default_str();
  cmd->add_option("--state", args->state,
                  "Initial state: \"px py pz vx vy vz ax ay az\" (one quoted argument or nine)")
      ->expected(1, 9)
      ->delimiter(' ')
      ->required();
  cmd->add_option("--theta", args->theta_s,
                  "Initial progress along the reference (s; default: the state's projection)");
  cmd->add_option("--theta-rate", args->theta_rate,
                  "Initial progress rate (default: the state's velocity along the reference)");
  cmd->add_flag("--no-easa", args->no_easa, "Drop the EASA term (the ablation)");
  cmd->add_option("--profile", args->profile,
                  "Planner profile: default or original (the authors' released code); the "
                  "options below given explicitly override it")
      ->capture_default_str();
  cmd->add_option("--max-speed", args->max_speed_mps, "Speed limit (m/s; default 3)");
  cmd->add_option("--max-acceleration", args->max_acceleration_mps2,
                  "Acceleration limit (m/s^2; default 6)");
  cmd->add_option("--max-jerk", args->max_jerk_mps3, "Jerk limit (m/s^3; default 8)");
  cmd->add_flag("--per-axis-limits", args->per_axis_limits,
                "Limits per axis, as the paper writes them");
  cmd->add_option("--interp", args->interpolation,
                  "ESDF interpolation: tricubic (default), trilinear or trilinear-fd");
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results in the output folder");
  args->map.RegisterMargin(cmd);
  cmd->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace eva::cli
