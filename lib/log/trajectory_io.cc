#include "eva/log/trajectory_io.h"

#include <filesystem>
#include <fstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log/log_formats.h"

namespace eva {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// .csv: EuRoC when the header says so or when the first field of the first
// row is a nanosecond time stamp; eva's CSV otherwise.
TrajectoryFormat DetectCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the log file");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("p_RS_R_x") != std::string::npos || line.rfind("#timestamp", 0) == 0) {
      return TrajectoryFormat::kEuroc;
    }
    const std::vector<std::string> f = SplitFields(line);
    if (f.empty()) continue;
    int64_t stamp = 0;
    if (f.size() >= 8 && ParseInteger(f[0], &stamp) && stamp > 100'000'000'000'000'000LL) {
      return TrajectoryFormat::kEuroc;
    }
    return TrajectoryFormat::kEvaCsv;
  }
  throw Error(path + ": the file is empty");
}

TrajectoryFormat Resolve(const std::string& path, TrajectoryFormat format) {
  if (format != TrajectoryFormat::kAuto) return format;
  const std::string ext = Extension(path);
  if (ext == ".bag") return TrajectoryFormat::kBag;
  if (ext == ".tum" || ext == ".txt") return TrajectoryFormat::kTum;
  if (ext == ".csv") return DetectCsv(path);
  throw Error(path + ": cannot tell the log format from the extension '" + ext +
              "' (.csv, .tum, .txt, .bag); give --format csv|tum|euroc|bag");
}

}  // namespace

TrajectoryFormat ParseTrajectoryFormat(const std::string& name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "csv") return TrajectoryFormat::kEvaCsv;
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  if (name == "bag") return TrajectoryFormat::kBag;
  throw Error("unknown log format '" + name + "' (auto, csv, tum, euroc, bag)");
}

std::string TrajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto:
      return "auto";
    case TrajectoryFormat::kEvaCsv:
      return "csv";
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kEuroc:
      return "euroc";
    case TrajectoryFormat::kBag:
      return "bag";
  }
  return "auto";
}

Trajectory ReadTrajectory(const std::string& path, const TrajectoryReadOptions& options,
                          TrajectoryReadSummary* summary_out) {
  TrajectoryReadSummary summary;
  summary.path = path;
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such log file");
  const TrajectoryFormat format = Resolve(path, options.format);
  summary.format = TrajectoryFormatName(format);
  if (format != TrajectoryFormat::kBag && !options.topic.empty()) {
    throw Error(path + ": --topic applies to bags only, this is read as " + summary.format);
  }
  internal::RowValidator validator(path, format == TrajectoryFormat::kBag ? "message" : "line",
                                   options.skip_bad_rows, &summary);
  Trajectory trajectory;
  switch (format) {
    case TrajectoryFormat::kEvaCsv:
      trajectory = internal::ReadEvaCsv(path, &validator);
      break;
    case TrajectoryFormat::kTum:
      trajectory = internal::ReadTum(path, &validator);
      break;
    case TrajectoryFormat::kEuroc:
      trajectory = internal::ReadEuroc(path, &validator);
      break;
    case TrajectoryFormat::kBag:
      trajectory = internal::ReadBag(path, options.topic, &validator, &summary);
      break;
    case TrajectoryFormat::kAuto:
      break;
  }
  if (trajectory.size() < 2) {
    throw Error(path + ": " + std::to_string(trajectory.size()) +
                " valid samples; a trajectory needs at least two" +
                (summary.bad_rows > 0
                     ? " (" + std::to_string(summary.bad_rows) + " bad rows skipped)"
                     : std::string()));
  }
  if (options.derive_missing) {
    try {
      DifferentiateTrajectory(&trajectory, options.differentiator);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
  if (summary_out != nullptr) *summary_out = summary;
  return trajectory;
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory, TrajectoryFormat format,
                     bool overwrite, const std::string& topic) {
  if (format == TrajectoryFormat::kAuto) {
    const std::string ext = Extension(path);
    if (ext == ".bag") {
      format = TrajectoryFormat::kBag;
    } else if (ext == ".tum" || ext == ".txt") {
      format = TrajectoryFormat::kTum;
    } else if (ext == ".csv") {
      format = TrajectoryFormat::kEvaCsv;
    } else {
      throw Error(path + ": cannot tell the log format from the extension '" + ext + "'");
    }
  }
  WriteFileAtomically(path, overwrite, [&](const std::string& tmp) {
    switch (format) {
      case TrajectoryFormat::kEvaCsv:
        internal::WriteEvaCsv(tmp, trajectory);
        break;
      case TrajectoryFormat::kTum:
        internal::WriteTum(tmp, trajectory);
        break;
      case TrajectoryFormat::kEuroc:
        internal::WriteEuroc(tmp, trajectory);
        break;
      case TrajectoryFormat::kBag:
        internal::WriteBag(tmp, trajectory, topic);
        break;
      case TrajectoryFormat::kAuto:
        break;
    }
  });
}

}  // namespace eva
