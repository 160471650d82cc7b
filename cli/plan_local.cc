// eva plan local: one High-level MPCC solve from a state on a reference.
//   eva plan local --map MAP --reference reference.csv --state "px py pz vx vy vz ax ay az"
//                  [--theta T] [--theta-rate R] [--no-easa] --out DIR
// The use case is PlanLocal (eva/app/plan_local.h). Writes DIR/horizon.csv
// and DIR/summary.json. Exit 0 when the plan is usable (every knot outside
// the inflated obstacles, its speed, acceleration and jerk within the
// limits up to the tolerance), 1 otherwise (the files are written either
// way).
#include "eva/app/plan_local.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "eva/app/points_csv.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/sim/planner_registry.h"
#include "log_reading.h"
#include "map_options.h"

namespace eva::cli {
namespace {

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

int Run(LocalArguments args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  if (args.state.size() != 9) throw Error("--state takes 9 numbers: px py pz vx vy vz ax ay az");
  LocalPlanRequest request;
  request.state.position_m = {args.state[0], args.state[1], args.state[2]};
  request.state.velocity_mps = {args.state[3], args.state[4], args.state[5]};
  request.state.acceleration_mps2 = {args.state[6], args.state[7], args.state[8]};
  request.theta_s = args.theta_s;
  request.theta_rate = args.theta_rate;
  const MpccState& state = request.state;
  if (!state.position_m.allFinite() || !state.velocity_mps.allFinite() ||
      !state.acceleration_mps2.allFinite() || !std::isfinite(args.theta_s.value_or(0.0)) ||
      !std::isfinite(args.theta_rate.value_or(0.0))) {
    throw Error("--state, --theta and --theta-rate must be finite numbers");
  }
  // The profile's options, then the ones given.
  FlightOptions& options = request.options = ProfileOptions(args.profile);
  HighLevelMpccOptions& mpcc = options.mpcc;
  if (args.no_easa) mpcc.use_easa = false;
  if (args.max_speed_mps) mpcc.max_speed_mps = *args.max_speed_mps;
  if (args.max_acceleration_mps2) mpcc.max_acceleration_mps2 = *args.max_acceleration_mps2;
  if (args.max_jerk_mps3) mpcc.max_jerk_mps3 = *args.max_jerk_mps3;
  if (args.per_axis_limits) mpcc.per_axis_limits = true;
  if (args.interpolation) options.reference.interpolation = ParseInterpolation(*args.interpolation);
  request.reference = ReferenceTrajectory(ReadPointsCsv(args.reference), args.reference_dt_s);
  request.reference_name = args.reference;
  request.map = args.map.Source();
  CheckOutputDirectory(args.out, LocalPlanFileNames(), args.force);
  const LocalPlanReport report = PlanLocal(request);
  PrintLoaded(report.map);
  WriteLocalPlanDirectory(args.out, report, args.force);
  PrintLines("eva: ", report.Text());
  std::cerr << "eva: wrote " << args.out << "/\n";
  return report.Usable() ? 0 : 1;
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
