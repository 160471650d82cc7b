#include "eva/log/trajectory_io.h"

#include <algorithm>
#include <filesystem>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "log_formats.h"

namespace eva {

std::vector<std::string> LogFormatNames(bool writable) {
  std::vector<std::string> names;
  for (const internal::LogFormat& f : internal::LogFormatTable()) {
    if (!writable || f.write != nullptr) names.push_back(f.name);
  }
  return names;
}

std::string LogFormatHelp() {
  std::string help;
  for (const internal::LogFormat& f : internal::LogFormatTable()) {
    std::string ext;
    for (const auto& e : f.extensions) ext += (ext.empty() ? "" : " ") + e;
    if (f.directory) ext += " or a folder";
    help += std::string(f.name) + " (" + ext + "): " + f.description +
            (f.write != nullptr ? "; written" : "") + "\n";
  }
  return help;
}

std::string LogFormatExtension(const std::string& name) {
  for (const internal::LogFormat& f : internal::LogFormatTable()) {
    if (name == f.name) return f.extensions.front();
  }
  return "";
}

namespace {

const internal::LogFormat& FormatOf(const std::string& path, const std::string& name) {
  return name == "auto" ? internal::DetectLogFormat(path) : internal::FindLogFormat(name);
}

}  // namespace

Trajectory ReadTrajectory(const std::string& path, const TrajectoryReadOptions& options,
                          TrajectoryReadSummary* summary_out) {
  TrajectoryReadSummary summary;
  summary.path = path;
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path) && !fs::is_directory(path)) {
    throw Error(path + ": no such log file");
  }
  const internal::LogFormat& format = FormatOf(path, options.format);
  summary.format = format.name;
  if (fs::is_directory(path) && !format.directory) {
    throw Error(path + ": a folder, not a " + std::string(format.name) + " log");
  }
  if (!format.has_topics && !options.topic.empty()) {
    throw Error(path + ": --topic applies to bags, MCAP, ULog files and Motive exports; this is " +
                "read as " + summary.format);
  }
  if (options.frame != "enu" && summary.format != "ulog" && summary.format != "bag2" &&
      summary.format != "mcap" && summary.format != "motive") {
    throw Error(path + ": --frame applies to PX4's logs (ULog files, px4_msgs topics of ROS 2 " +
                "bags: NED) and Motive exports (Y up); this is read as " + summary.format);
  }
  // The text formats (those without magic bytes) have lines, the others
  // messages.
  internal::RowValidator validator(path, format.magic.empty() ? "line" : "message",
                                   options.skip_bad_rows, &summary);
  Trajectory trajectory = format.read(path, options, &validator, &summary);
  if (trajectory.size() < 2) {
    throw Error(path + ": " + std::to_string(trajectory.size()) +
                " valid samples; a trajectory needs at least two" +
                (summary.bad_rows > 0
                     ? " (" + std::to_string(summary.bad_rows) + " bad rows skipped)"
                     : std::string()));
  }
  if (options.derive_missing) {
    try {
      // PX4's position jumps at its estimator's resets (kept as logged):
      // the derivatives are fitted on either side.
      std::vector<double> resets_s;
      for (const EstimatorReset& r : summary.estimator_resets) resets_s.push_back(r.t_s);
      DifferentiateTrajectory(&trajectory, options.differentiator, resets_s);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
  if (summary_out != nullptr) *summary_out = summary;
  return trajectory;
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                     const std::string& format_name, bool overwrite, const std::string& topic) {
  const internal::LogFormat* format = nullptr;
  if (format_name == "auto") {
    const std::string ext = std::filesystem::path(path).extension().string();
    for (const internal::LogFormat& f : internal::LogFormatTable()) {
      const bool by_extension =
          std::find(f.extensions.begin(), f.extensions.end(), ext) != f.extensions.end();
      // .csv: eva's own CSV, not EuRoC's (whose claim reads the file).
      if (by_extension && f.write != nullptr && f.claims == nullptr) {
        format = &f;
        break;
      }
    }
    if (format == nullptr) {
      throw Error(path + ": cannot tell the log format to write from the extension '" + ext + "'");
    }
  } else {
    format = &internal::FindLogFormat(format_name);
  }
  if (format->write == nullptr) {
    std::string names;
    for (const auto& n : LogFormatNames(true)) names += (names.empty() ? "" : ", ") + n;
    throw Error(path + ": eva does not write " + std::string(format->name) + " files (" + names +
                ")");
  }
  WriteFileAtomically(path, overwrite,
                      [&](const std::string& tmp) { format->write(tmp, trajectory, topic); });
}

void WriteFlightMcap(const std::string& path, const Trajectory& flown,
                     const std::vector<TimedPath>& plans, bool overwrite) {
  WriteFileAtomically(path, overwrite, [&](const std::string& tmp) {
    internal::WriteMcap(tmp, flown, "/eva/odometry", plans);
  });
}

LogInfo ReadLogInfo(const std::string& path, const std::string& format_name) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path) && !fs::is_directory(path)) {
    throw Error(path + ": no such log file");
  }
  const internal::LogFormat& format = FormatOf(path, format_name);
  if (format.info != nullptr) {
    LogInfo info = format.info(path);
    info.path = path;
    info.format = format.name;
    return info;
  }
  TrajectoryReadOptions options;
  options.format = format.name;
  options.derive_missing = false;
  TrajectoryReadSummary summary;
  const Trajectory t = ReadTrajectory(path, options, &summary);
  LogInfo info;
  info.path = path;
  info.format = format.name;
  info.start_s = t.samples.front().t_s;
  info.end_s = t.samples.back().t_s;
  LogTopicInfo rows;
  rows.name = "rows";
  rows.count = static_cast<int64_t>(t.size());
  rows.first_s = info.start_s;
  rows.last_s = info.end_s;
  info.topics.push_back(rows);
  if (summary.duplicate_stamps > 0) {
    info.info.emplace_back("duplicate_stamps", std::to_string(summary.duplicate_stamps));
  }
  return info;
}

}  // namespace eva
