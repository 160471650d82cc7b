// eva compare REF EST: the error of a trajectory against a reference.
//   eva compare REF EST [--format F | --ref-format F --est-format F]
//       [--ref-topic T] [--est-topic T] [--align none|origin|se3|posyaw]
//       [--max-dt S] [--interpolate] [--max-gap S] [--offset S] --out DIR
//       [--json] [--plot]
// Writes DIR/compare.json, DIR/errors.csv (per matched pair) and
// DIR/estimate_aligned.tum (evo reads it). Prints the table on stdout (the
// JSON with --json). Exit 2 on bad input, including no matched time stamps.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/eval/trajectory_comparison.h"
#include "eva/log/trajectory_io.h"
#include "log_reading.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct CompareArguments {
  std::string ref, est;
  std::string format, ref_format, est_format;
  std::string ref_topic, est_topic;
  std::string frame = "enu";
  std::string align = "none";
  CompareOptions options;
  bool skip_bad_rows = false, keep_invalid = false;
  std::string out;
  bool force = false, json = false, plot = false;
  std::string plot_mode = "auto";
};

nlohmann::json StatsJson(const SampleStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std_dev},
          {"min", s.min},   {"max", s.max},   {"count", s.count}};
}

// One of the two logs: its own format and topic, the options both share.
Trajectory Read(const CompareArguments& args, const std::string& path, const std::string& format,
                const std::string& topic, nlohmann::json* info) {
  TrajectoryReadOptions o;
  o.format = !format.empty() ? format : !args.format.empty() ? args.format : "auto";
  o.topic = topic;
  o.frame = args.frame;
  o.skip_bad_rows = args.skip_bad_rows;
  o.keep_invalid_estimates = args.keep_invalid;
  return ReadLogReporting(path, o, info);
}

int Run(CompareArguments args) {
  args.options.alignment = ParseAlignmentMode(args.align);
  std::string error;
  if (!args.options.association.IsValid(&error)) throw Error(error);
  const std::vector<std::string> files = {"compare.json", "errors.csv", "estimate_aligned.tum"};
  CheckOutputDirectory(args.out, files, args.force);
  nlohmann::json j;
  const Trajectory ref = Read(args, args.ref, args.ref_format, args.ref_topic, &j["ref"]);
  const Trajectory est = Read(args, args.est, args.est_format, args.est_topic, &j["est"]);
  const TrajectoryComparison c = CompareTrajectories(ref, est, args.options);
  std::cerr << "eva compare: " << c.association.Describe() << "\n";
  j["association"] = {{"mode", args.options.association.interpolate ? "interpolate" : "nearest"},
                      {"matched", c.association.matched()},
                      {"candidates", c.association.candidates},
                      {"max_dt_s", args.options.association.max_dt_s},
                      {"largest_dt_s", c.association.max_abs_dt_s},
                      {"offset_s", args.options.association.est_time_offset_s}};
  const Eigen::Matrix3d& r = c.alignment.rotation;
  j["alignment"] = {
      {"mode", AlignmentModeName(args.options.alignment)},
      {"rotation",
       {{r(0, 0), r(0, 1), r(0, 2)}, {r(1, 0), r(1, 1), r(1, 2)}, {r(2, 0), r(2, 1), r(2, 2)}}},
      {"translation",
       {c.alignment.translation.x(), c.alignment.translation.y(), c.alignment.translation.z()}}};
  j["position_error_m"] = StatsJson(c.position);
  j["axis_rmse_m"] = {c.axis_rmse_m.x(), c.axis_rmse_m.y(), c.axis_rmse_m.z()};
  if (c.speed.count > 0) j["speed_error_mps"] = StatsJson(c.speed);

  std::string csv = "t,t_from_start,error_m,ex,ey,ez,speed_error_mps,ref_x,ref_y,ref_z,x,y,z\n";
  char row[320];
  for (int k = 0; k < c.association.matched(); ++k) {
    const Eigen::Vector3d& e = c.error_m[k];
    const Eigen::Vector3d& p = c.association.ref_position_m[k];
    const Eigen::Vector3d q = p + e;
    std::snprintf(row, sizeof(row),
                  "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                  c.association.t_s[k], c.association.t_s[k] - c.association.t_s[0],
                  c.position_error_m[k], e.x(), e.y(), e.z(),
                  c.speed_error_mps.empty() ? "" : std::to_string(c.speed_error_mps[k]).c_str(),
                  p.x(), p.y(), p.z(), q.x(), q.y(), q.z());
    csv += row;
  }
  CreateOutputDirectory(args.out);
  const std::string dir = args.out + "/";
  WriteFileAtomically(dir + "errors.csv", args.force, csv);
  WriteTrajectory(dir + "estimate_aligned.tum", c.aligned_estimate, "tum", args.force);
  WriteFileAtomically(dir + "compare.json", args.force, j.dump(2) + "\n");
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    const auto line = [](const char* name, const SampleStatistics& s, const char* unit) {
      std::printf("%-22s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f  %s\n", name, s.rmse, s.mean, s.median,
                  s.std_dev, s.min, s.max, unit);
    };
    std::printf("%-22s %9s %9s %9s %9s %9s %9s\n", "", "rmse", "mean", "median", "std", "min",
                "max");
    line("position error (APE)", c.position, "m");
    if (c.speed.count > 0) line("speed error", c.speed, "m/s");
    std::printf("per-axis RMSE          x %.4f  y %.4f  z %.4f m; %d pairs, align %s\n",
                c.axis_rmse_m.x(), c.axis_rmse_m.y(), c.axis_rmse_m.z(), c.association.matched(),
                AlignmentModeName(args.options.alignment).c_str());
  }
  if (args.plot) RunPlotScript("plot_compare.py", {args.out, "--plot-mode", args.plot_mode});
  return 0;
}

}  // namespace

void AddCompare(CLI::App* parent) {
  auto args = std::make_shared<CompareArguments>();
  auto* cmd = parent->add_subcommand("compare", "Error of a trajectory against a reference");
  cmd->add_option("ref", args->ref, "Reference log (see eva log formats)")->required();
  cmd->add_option("est", args->est, "Estimated / flown / planned log")->required();
  cmd->add_option("--format", args->format, "Format of both logs (auto, " + FormatNames() + ")");
  cmd->add_option("--ref-format", args->ref_format, "Format of REF");
  cmd->add_option("--est-format", args->est_format, "Format of EST");
  cmd->add_option("--ref-topic", args->ref_topic, std::string(kTopicHelp) + " of REF");
  cmd->add_option("--est-topic", args->est_topic, "Topic of EST");
  cmd->add_option("--frame", args->frame, kFrameHelp)->capture_default_str();
  cmd->add_option("--align", args->align, "none, origin, se3 (Umeyama) or posyaw (4 DoF)")
      ->capture_default_str();
  cmd->add_option("--max-dt", args->options.association.max_dt_s,
                  "Nearest-stamp association: largest |dt| (s)")
      ->capture_default_str();
  cmd->add_flag("--interpolate", args->options.association.interpolate,
                "Interpolate REF at EST's stamps instead");
  cmd->add_option("--max-gap", args->options.association.max_gap_s,
                  "Interpolation: largest gap between REF samples (s)")
      ->capture_default_str();
  cmd->add_option("--offset", args->options.association.est_time_offset_s,
                  "Added to EST's stamps (s)");
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows, "Skip and count malformed rows");
  cmd->add_flag("--keep-invalid", args->keep_invalid, kKeepInvalidHelp);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->add_flag("--json", args->json, "Print compare.json on stdout instead of the table");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  AddPlotModeOption(cmd, &args->plot_mode);
  cmd->callback([args]() { Run(*args); });
}

}  // namespace eva::cli
