// eva plan local: one High-level MPCC solve from a state on a reference.
//   eva plan local --map MAP --reference reference.csv --state "px py pz vx vy vz ax ay az"
//                  [--theta T] [--theta-rate R] [--no-easa] --out DIR
// Writes DIR/horizon.csv (t, p, v, a, j, theta, theta rate, eta, ESDF) and
// DIR/summary.json.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/plan/high_level_mpcc.h"
#include "map_options.h"
#include "points_csv.h"

namespace eva::cli {
namespace {

struct LocalArguments {
  MapArguments map;
  std::string reference;
  double reference_dt_s = 0.05;
  std::vector<double> state;
  double theta_s = 0.0, theta_rate = 0.0;
  bool no_easa = false;
  HighLevelMpccOptions mpcc;
  std::string interpolation = "tricubic";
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

void Run(LocalArguments args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  if (args.state.size() != 9) throw Error("--state takes 9 numbers: px py pz vx vy vz ax ay az");
  MpccState initial;
  initial.position_m = {args.state[0], args.state[1], args.state[2]};
  initial.velocity_mps = {args.state[3], args.state[4], args.state[5]};
  initial.acceleration_mps2 = {args.state[6], args.state[7], args.state[8]};
  initial.theta_s = args.theta_s;
  initial.theta_rate = args.theta_rate;
  if (!initial.position_m.allFinite() || !initial.velocity_mps.allFinite() ||
      !initial.acceleration_mps2.allFinite() || !std::isfinite(initial.theta_s) ||
      !std::isfinite(initial.theta_rate)) {
    throw Error("--state, --theta and --theta-rate must be finite numbers");
  }
  args.mpcc.use_easa = !args.no_easa;
  std::string error;
  if (!args.mpcc.IsValid(&error)) throw Error(error);
  const Interpolation interpolation = ParseInterpolation(args.interpolation);
  const ReferenceTrajectory reference(ReadPointsCsv(args.reference), args.reference_dt_s);
  CheckOutputDirectory(args.out, {"horizon.csv", "summary.json"}, args.force);

  const MapWithField m = LoadMapWithField(args.map);
  if (!m.esdf.spec().Contains(initial.position_m))
    throw Error("the state's position lies outside the map");
  const EsdfInterpolator field(m.esdf, interpolation);
  HighLevelMpcc mpcc(field, reference, args.mpcc);
  const HighLevelMpccSummary s = mpcc.Solve(initial);
  const std::vector<MpccKnotSample> horizon = mpcc.Horizon();

  nlohmann::json j;
  j["map"] = m.map.summary.path;
  j["reference"] = args.reference;
  j["easa"] = args.mpcc.use_easa;
  j["horizon"] = args.mpcc.horizon;
  j["dt_s"] = args.mpcc.dt_s;
  j["iterations"] = s.iterations;
  j["initial_cost"] = s.initial_cost;
  j["final_cost"] = s.final_cost;
  j["costs"] = {{"tracking", s.tracking_cost},
                {"progress", s.progress_cost},
                {"easa", s.easa_cost},
                {"collision", s.collision_cost},
                {"feasibility", s.feasibility_cost}};
  j["termination"] = s.termination;
  j["converged"] = s.converged;
  j["solve_ms"] = s.solve_ms;
  double min_distance = 1e9, max_speed = 0.0;
  for (const auto& k : horizon) {
    min_distance = std::min(min_distance, k.distance_m);
    max_speed = std::max(max_speed, k.velocity_mps.norm());
  }
  j["min_distance_m"] = min_distance;
  j["max_speed_mps"] = max_speed;
  CreateOutputDirectory(args.out);
  WriteFileAtomically(args.out + "/horizon.csv", args.force, HorizonCsv(horizon));
  WriteFileAtomically(args.out + "/summary.json", args.force, j.dump(2) + "\n");
  std::cerr << "eva: " << s.BriefReport() << "\neva: wrote " << args.out << "/\n";
}

}  // namespace

void AddPlanLocal(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("local", "One High-level MPCC solve (EASA) on a reference");
  auto args = std::make_shared<LocalArguments>();
  HighLevelMpccOptions& o = args->mpcc;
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
  cmd->add_option("--theta", args->theta_s, "Initial progress along the reference (s)")
      ->capture_default_str();
  cmd->add_option("--theta-rate", args->theta_rate, "Initial progress rate")->capture_default_str();
  cmd->add_flag("--no-easa", args->no_easa, "Drop the EASA term (the ablation)");
  cmd->add_option("--max-speed", o.max_speed_mps, "Speed limit (m/s)")->capture_default_str();
  cmd->add_option("--max-acceleration", o.max_acceleration_mps2, "Acceleration limit (m/s^2)")
      ->capture_default_str();
  cmd->add_option("--max-jerk", o.max_jerk_mps3, "Jerk limit (m/s^3)")->capture_default_str();
  cmd->add_flag("--per-axis-limits", o.per_axis_limits,
                "Limits per axis, as the paper writes them");
  cmd->add_option("--interp", args->interpolation, "ESDF interpolation: tricubic or trilinear")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results in the output folder");
  cmd->callback([args] { Run(*args); });
}

}  // namespace eva::cli
