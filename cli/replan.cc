// eva replan: what the planner would have planned on a logged flight.
//   eva replan --map MAP --log LOG [--format F] [--topic T] [--route log|goal]
//       [--every K] [--no-closed-loop] [planner options as eva fly] [--margin M]
//       --out DIR [--plot [--plot-mode xy|xz|yz]]
// The use case is ReplanLog (eva/app/replan.h): the open-loop plans from the
// logged states and the re-flight, compared with the log. Writes DIR/
// (WriteReplanDirectory) and a one-screen summary on stdout. Exit 1 when the
// re-flight did not reach the log's end.
#include "eva/app/replan.h"

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "flight_arguments.h"
#include "log_reading.h"
#include "map_options.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct ReplanArguments {
  MapArguments map;
  std::string log, format = "auto", topic, frame = "enu";
  std::string route = "log";
  bool skip_bad_rows = false, keep_invalid = false;
  int every = 20;
  bool no_closed_loop = false;
  FlightArguments flight;
  std::string out;
  bool force = false, plot = false;
  std::string plot_mode = "auto";
};

int Run(const ReplanArguments& args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  if (args.route != "log" && args.route != "goal") {
    throw Error("--route: '" + args.route + "' is neither log nor goal");
  }
  ReplanRequest request;
  request.along_route = args.route == "log";
  request.options = args.flight.ToOptions(args.map.inflation_radius_m);
  CheckOutputDirectory(args.out, ReplanFileNames(), args.force);
  request.log_path = args.log;
  request.read.format = args.format;
  request.read.topic = args.topic;
  request.read.frame = args.frame;
  request.read.skip_bad_rows = args.skip_bad_rows;
  request.read.keep_invalid_estimates = args.keep_invalid;
  request.log = ReadLogPrinting(args.log, request.read);
  request.map = args.map.Source();
  request.every = args.every;
  request.closed_loop = !args.no_closed_loop;
  ReplanReport report = ReplanLog(request);
  WriteReplanDirectory(args.out, report, args.force);
  std::fputs(report.Text().c_str(), stdout);
  if (args.plot) {
    RunPlotScript("plot_replan.py",
                  {args.out, report.json["map"].get<std::string>(), "--plot-mode", args.plot_mode});
  }
  if (report.ReflightReachedGoal()) return 0;
  if (!report.refly->summary.message.empty()) {
    std::cerr << "eva replan: the re-flight: " << report.refly->summary.message << "\n";
  }
  return 1;
}

}  // namespace

void AddReplan(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<ReplanArguments>();
  auto* cmd = parent->add_subcommand("replan", "Replan on a logged flight and compare");
  args->map.Register(cmd, /*positional=*/false);
  args->map.RegisterMargin(cmd);
  cmd->add_option("--log", args->log, "Logged flight (see eva log formats)")->required();
  cmd->add_option("--format", args->format, "Log format (auto, " + FormatNames() + ")")
      ->capture_default_str();
  cmd->add_option("--topic", args->topic, kTopicHelp);
  cmd->add_option("--frame", args->frame, kFrameHelp)->capture_default_str();
  cmd->add_option("--route", args->route,
                  "References along the logged path (log) or by A* to its last point (goal)")
      ->capture_default_str();
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows, "Skip and count malformed rows");
  cmd->add_flag("--keep-invalid", args->keep_invalid, kKeepInvalidHelp);
  cmd->add_option("--every", args->every, "Replan at every K-th logged sample")
      ->capture_default_str();
  cmd->add_flag("--no-closed-loop", args->no_closed_loop, "Only the open-loop replans");
  args->flight.Register(cmd);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  AddPlotModeOption(cmd, &args->plot_mode);
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
