// eva compare REF EST: the error of a trajectory against a reference.
//   eva compare REF EST [--format F | --ref-format F --est-format F]
//       [--ref-topic T] [--est-topic T] [--align none|origin|se3|posyaw]
//       [--max-dt S] [--interpolate] [--max-gap S] [--offset S] --out DIR
//       [--json] [--plot]
// The use case is Compare (eva/app/compare.h). Writes DIR/compare.json,
// DIR/errors.csv and DIR/estimate_aligned.tum; prints the table on stdout
// (the JSON with --json). Exit 2 on bad input, including no matched time
// stamps.
#include "eva/app/compare.h"

#include <iostream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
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

// One of the two logs: its own format and topic, the options both share.
LogRead Read(const CompareArguments& args, const std::string& path, const std::string& format,
             const std::string& topic) {
  TrajectoryReadOptions o;
  o.format = !format.empty() ? format : !args.format.empty() ? args.format : "auto";
  o.topic = topic;
  o.frame = args.frame;
  o.skip_bad_rows = args.skip_bad_rows;
  o.keep_invalid_estimates = args.keep_invalid;
  return ReadLogPrinting(path, o);
}

void Run(CompareArguments args) {
  args.options.alignment = ParseAlignmentMode(args.align);
  std::string error;
  if (!args.options.association.IsValid(&error)) throw Error(error);
  CheckOutputDirectory(args.out, CompareFileNames(), args.force);
  LogRead ref = Read(args, args.ref, args.ref_format, args.ref_topic);
  LogRead est = Read(args, args.est, args.est_format, args.est_topic);
  const CompareReport report = Compare(std::move(ref), std::move(est), args.options);
  std::cerr << "eva compare: " << report.comparison.association.Describe() << "\n";
  WriteCompareDirectory(args.out, report, args.force);
  std::cout << (args.json ? report.Json().dump(2) + "\n" : report.Table());
  if (args.plot) RunPlotScript("plot_compare.py", {args.out, "--plot-mode", args.plot_mode});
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
