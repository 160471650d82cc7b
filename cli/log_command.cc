// eva log: what a flight log holds, and converting between formats.
//   eva log info FILE [--format F] [--json]
//   eva log convert IN OUT [--format F] [--out-format F] [--topic T] [--frame enu|ned|motive]
//                   [--skip-bad-rows] [--keep-invalid] [--force]
//   eva log formats
// info prints, for any format, the topics or messages with their type,
// count, rate and time span (for ULog files also the info messages, the
// dropouts and the logged strings, as pyulog's ulog_info and ulog_messages
// do); --json prints one object on stdout instead. convert reads IN as
// `eva compare` reads a log and writes OUT in its format (TUM, eva CSV,
// EuRoC, ROS1 bag or MCAP, by extension or --out-format).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "eva/log/log_info_json.h"
#include "eva/log/trajectory_io.h"
#include "log_reading.h"

namespace eva::cli {
namespace {

// pyulog's ulog_info layout for ULog files; a table of topics otherwise.
void PrintInfo(const LogInfo& info) {
  if (info.format == "ulog") {
    std::printf("Logging start time: %s, duration: %s\n", ClockText(info.start_s).c_str(),
                ClockText(info.end_s - info.start_s).c_str());
    const auto& d = info.dropouts_ms;
    if (d.empty()) {
      std::printf("No Dropouts\n");
    } else {
      int64_t total = 0, max = 0;
      for (int x : d) {
        total += x;
        max = std::max<int64_t>(max, x);
      }
      std::printf("Dropouts: count: %zu, total duration: %.1f s, max: %lld ms, mean: %lld ms\n",
                  d.size(), total / 1000.0, static_cast<long long>(max),
                  static_cast<long long>(total / static_cast<int64_t>(d.size())));
    }
    std::printf("Info Messages:\n");
    for (const auto& [key, value] : info.info) {
      if (key.rfind("perf_", 0) != 0) std::printf(" %s: %s\n", key.c_str(), value.c_str());
    }
    std::printf("\n%-41s %-7s, %-10s\n", "Name (multi id, message size in bytes)",
                "number of data points", "total bytes");
    for (const LogTopicInfo& t : info.topics) {
      const std::string name =
          t.name + " (" + std::to_string(t.multi_id) + ", " + std::to_string(t.message_size) + ")";
      std::printf(" %-40s %7lld %10lld\n", name.c_str(), static_cast<long long>(t.count),
                  static_cast<long long>(t.count * t.message_size));
    }
    if (!info.messages.empty()) std::printf("\nLogged messages:\n");
    for (const std::string& m : info.messages) std::printf("%s\n", m.c_str());
    return;
  }
  std::printf("%s: %s, %.3f s from %.3f to %.3f s\n", info.path.c_str(), info.format.c_str(),
              info.end_s - info.start_s, info.start_s, info.end_s);
  // Columns as wide as their longest entry (ROS topic and type names run long).
  int topic_width = 5, type_width = 4;
  for (const LogTopicInfo& t : info.topics) {
    topic_width = std::max(topic_width, static_cast<int>(t.name.size()));
    type_width = std::max(type_width, static_cast<int>(t.type.size()));
  }
  std::printf("%-*s %-*s %9s %9s %12s\n", topic_width, "topic", type_width, "type", "count",
              "rate Hz", "span s");
  for (const LogTopicInfo& t : info.topics) {
    std::printf("%-*s %-*s %9lld %9.2f %12.3f\n", topic_width, t.name.c_str(), type_width,
                t.type.empty() ? "-" : t.type.c_str(), static_cast<long long>(t.count), t.RateHz(),
                t.last_s - t.first_s);
  }
  for (const auto& [key, value] : info.info) std::printf("%s: %s\n", key.c_str(), value.c_str());
  if (info.tf_edges.empty()) return;
  std::printf("\nTF transforms (a chain of them is read with --topic /tf:PARENT.CHILD):\n");
  int parent_width = 6, child_width = 5;
  for (const LogTfEdge& e : info.tf_edges) {
    parent_width = std::max(parent_width, static_cast<int>(e.parent.size()));
    child_width = std::max(child_width, static_cast<int>(e.child.size()));
  }
  std::printf("%-*s %-*s %9s\n", parent_width, "parent", child_width, "child", "count");
  for (const LogTfEdge& e : info.tf_edges) {
    std::printf("%-*s %-*s %9lld%s\n", parent_width, e.parent.c_str(), child_width, e.child.c_str(),
                static_cast<long long>(e.count), e.fixed ? " static" : "");
  }
}

struct ConvertArguments {
  std::string in, out, format = "auto", out_format = "auto", topic, frame = "enu";
  bool skip_bad_rows = false, keep_invalid = false, force = false;
};

}  // namespace

void AddLog(CLI::App* parent) {
  CLI::App* log = parent->add_subcommand("log", "What a flight log holds; converting formats");
  log->require_subcommand(1);

  auto info_path = std::make_shared<std::string>();
  auto info_format = std::make_shared<std::string>("auto");
  auto json = std::make_shared<bool>(false);
  CLI::App* info = log->add_subcommand("info", "Topics or messages, counts, rates and time spans");
  info->add_option("file", *info_path, "Flight log (any format; a ROS 2 bag folder)")->required();
  info->add_option("--format", *info_format, "Log format (default: from the file)");
  info->add_flag("--json", *json, "Print one JSON object on stdout");
  info->callback([=] {
    const LogInfo i = ReadLogInfo(*info_path, *info_format);
    if (*json) {
      std::cout << LogInfoJson(i).dump(2) << "\n";
    } else {
      PrintInfo(i);
    }
  });

  auto c = std::make_shared<ConvertArguments>();
  CLI::App* convert = log->add_subcommand("convert", "Convert a flight log to another format");
  convert->add_option("in", c->in, "Flight log to read")->required();
  convert->add_option("out", c->out, "Flight log to write (.tum, .csv, .bag, .mcap)")->required();
  convert->add_option("--format", c->format, "Format of IN (default: from the file)");
  convert->add_option("--out-format", c->out_format, "Format of OUT (default: its extension)");
  convert->add_option("--topic", c->topic, std::string(kTopicHelp) + " of IN");
  convert->add_option("--frame", c->frame, kFrameHelp);
  convert->add_flag("--skip-bad-rows", c->skip_bad_rows, "Skip and count malformed rows");
  convert->add_flag("--keep-invalid", c->keep_invalid, kKeepInvalidHelp);
  convert->add_flag("--force", c->force, "Overwrite OUT");
  convert->callback([c] {
    CheckOutputPath(c->out, c->force);
    TrajectoryReadOptions read;
    read.format = c->format;
    read.topic = c->topic;
    read.frame = c->frame;
    read.skip_bad_rows = c->skip_bad_rows;
    read.keep_invalid_estimates = c->keep_invalid;
    read.derive_missing = false;  // What the log holds, as it holds it.
    const LogRead log = ReadLogPrinting(c->in, read);
    WriteTrajectory(c->out, log.trajectory, c->out_format, c->force);
    std::cerr << "eva log convert: " << log.trajectory.size() << " samples from " << c->in << " ("
              << log.summary.format << ") to " << c->out << "\n";
  });

  CLI::App* formats = log->add_subcommand("formats", "The log formats eva reads and writes");
  formats->callback([] { std::cout << LogFormatHelp(); });
}

}  // namespace eva::cli
