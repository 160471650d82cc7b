// The table of log formats (log_formats.h): one entry per format.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"
#include "ros2_bag.h"

namespace eva::internal {
namespace {

namespace fs = std::filesystem;

// The readers of the text formats, which have no topic.
template <Trajectory (*Read)(const std::string&, RowValidator*)>
Trajectory Text(const std::string& path, const TrajectoryReadOptions&, RowValidator* validator,
                TrajectoryReadSummary*) {
  return Read(path, validator);
}

template <void (*Write)(const std::string&, const Trajectory&)>
void TextWriter(const std::string& path, const Trajectory& trajectory, const std::string&) {
  Write(path, trajectory);
}

void OdometryMcap(const std::string& path, const Trajectory& trajectory, const std::string& topic) {
  WriteMcap(path, trajectory, topic, {});
}

}  // namespace

bool IsEurocCsv(const std::string& path) {
  bool euroc = false;
  try {
    ForEachTextLine(path, [&](int64_t number, std::string* line) {
      if (number == 1) StripByteOrderMark(line);
      if (line->find("p_RS_R_x") != std::string::npos || line->rfind("#timestamp", 0) == 0) {
        euroc = true;
        return false;
      }
      const std::vector<std::string> f = SplitFields(*line);
      if (f.empty()) return true;
      int64_t stamp = 0;
      euroc = f.size() >= 8 && ParseInteger(f[0], &stamp) && stamp > 100'000'000'000'000'000LL;
      return false;
    });
  } catch (const Error&) {
    return false;  // The reader of the format chosen says what is wrong.
  }
  return euroc;
}

const std::vector<LogFormat>& LogFormatTable() {
  static const std::vector<LogFormat> table = {
      {"motive",
       "OptiTrack Motive CSV export (a rigid body's position and quaternion; Y up)",
       {".csv"},
       "",
       false,
       true,
       ReadMotive,
       nullptr,
       MotiveInfo,
       IsMotiveCsv},
      {"rostopic",
       "ROS1's rostopic echo -p CSV of a topic (Odometry, PoseStamped, "
       "PoseWithCovarianceStamped, TransformStamped, PointStamped)",
       {".csv"},
       "",
       false,
       false,
       Text<ReadRostopicCsv>,
       nullptr,
       nullptr,
       IsRostopicCsv},
      {"euroc",
       "EuRoC MAV ground truth CSV (ns time stamps, p, q w first, v; or p alone: leica0)",
       {".csv"},
       "",
       false,
       false,
       Text<ReadEuroc>,
       TextWriter<WriteEuroc>,
       nullptr,
       IsEurocCsv},
      {"csv",
       "eva's CSV (a header naming t, x, y, z, and vx.., ax.., qx.. or yaw)",
       {".csv"},
       "",
       false,
       false,
       Text<ReadEvaCsv>,
       TextWriter<WriteEvaCsv>,
       nullptr,
       nullptr},
      {"tum",
       "TUM RGB-D (t x y z qx qy qz qw)",
       {".tum", ".txt"},
       "",
       false,
       false,
       Text<ReadTum>,
       TextWriter<WriteTum>,
       nullptr,
       nullptr},
      {"bag", "ROS1 bag", {".bag"}, "#ROSBAG", false, true, ReadBag, WriteBag, BagInfo, nullptr},
      {"bag2",
       "ROS 2 bag: a folder with metadata.yaml, a sqlite3 .db3 file, or a storage file rosbag2 "
       "compressed (.db3.zstd, .mcap.zstd)",
       {".db3", ".zstd"},
       std::string("SQLite format 3\0", 16),
       true,
       true,
       ReadRos2Bag,
       nullptr,
       Ros2BagInfo,
       nullptr},
      {"mcap",
       "MCAP of ROS 2 messages (CDR), or of ROS1 ones (a bag converted)",
       {".mcap"},
       std::string("\x89MCAP0\r\n", 8),
       false,
       true,
       ReadRos2Bag,
       OdometryMcap,
       Ros2BagInfo,
       nullptr},
      {"ulog",
       "PX4 ULog",
       {".ulg"},
       std::string("ULog\x01\x12\x35", 7),
       false,
       true,
       ReadUlogTrajectory,
       nullptr,
       UlogInfo,
       nullptr},
  };
  return table;
}

const LogFormat& FindLogFormat(const std::string& name) {
  for (const LogFormat& f : LogFormatTable()) {
    if (name == f.name) return f;
  }
  std::string names;
  for (const auto& n : LogFormatNames()) names += (names.empty() ? "" : ", ") + n;
  throw Error("unknown log format '" + name + "' (auto, " + names + ")");
}

const LogFormat& DetectLogFormat(const std::string& path) {
  const auto& table = LogFormatTable();
  if (fs::is_directory(path)) {
    for (const LogFormat& f : table) {
      if (f.directory) return f;
    }
  }
  // "groundtruth.txt.gz": the extension under gzip's.
  std::string ext = LowerCase(fs::path(path).extension().string());
  if (ext == ".gz") ext = LowerCase(fs::path(path).stem().extension().string());
  for (const LogFormat& f : table) {
    if (std::find(f.extensions.begin(), f.extensions.end(), ext) != f.extensions.end() &&
        (f.claims == nullptr || f.claims(path))) {
      return f;
    }
  }
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof(head));
  const size_t got = static_cast<size_t>(in.gcount());
  for (const LogFormat& f : table) {
    if (!f.magic.empty() && f.magic.size() <= got &&
        std::memcmp(head, f.magic.data(), f.magic.size()) == 0) {
      return f;
    }
  }
  std::string names;
  for (const auto& n : LogFormatNames()) names += (names.empty() ? "" : ", ") + n;
  throw Error(path + ": cannot tell the log format from its extension '" + ext +
              "' or its first bytes; give --format " + names);
}

}  // namespace eva::internal
