#include "ros2_bag.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cdr.h"
#include "decompression.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "pose_messages.h"
#include "px4_frames.h"
#include "topic_name.h"

namespace eva::internal {

namespace {

namespace fs = std::filesystem;

// The first bytes of the file at `path` (fewer when it is shorter).
std::string Head(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[5] = {};
  in.read(head, sizeof(head));
  return std::string(head, static_cast<size_t>(in.gcount()));
}

// MCAP by its magic bytes, else sqlite3; errors name `name`.
std::unique_ptr<Ros2Storage> Open(const std::string& path, bool keep_truncated,
                                  const std::string& name) {
  const std::string head = Head(path);
  if (head == "\x89MCAP") return OpenMcapStorage(path, keep_truncated, name);
  // (sqlite3 would open either as an empty database.)
  if (head.empty()) throw Error(name + ": an empty file, not a ROS 2 bag (sqlite3 or MCAP)");
  if (LowerCase(fs::path(name).extension().string()) == ".mcap" && head != "SQLit") {
    throw Error(name + ": not an MCAP file (no MCAP magic at its start)");
  }
  return OpenSqliteStorage(path, name);
}

// A message's data decompresses to at most this (1 GiB: rosbag2's messages,
// point clouds and images included, are far smaller).
constexpr uint64_t kMaxMessageBytes = uint64_t{1} << 30;

// A storage file decompresses to at most this many times its size, plus 1
// MiB: bags compress by far less (sqlite3 and MCAP files of pose messages a
// few times); zstd data that expand by more are not a bag (fuzz inputs).
constexpr uint64_t kMaxFileExpansion = 4096;

// metadata.yaml's compression fields, checked as rosbag2 reads them (the
// mode in any case); returns the mode in lower case, "" for none.
std::string CompressionMode(const YAML::Node& info, const std::string& metadata) {
  const auto field = [&](const char* key) {
    const YAML::Node node = info[key];
    if (node && !node.IsScalar()) throw Error(metadata + ": " + key + " is not a string");
    return node ? node.as<std::string>() : std::string();
  };
  const std::string mode = LowerCase(field("compression_mode"));
  if (mode != "" && mode != "none" && mode != "file" && mode != "message") {
    throw Error(metadata + ": compression_mode '" + field("compression_mode") +
                "' is none of NONE, FILE and MESSAGE");
  }
  const std::string format = field("compression_format");
  if (mode != "" && mode != "none" && format != "zstd") {
    throw Error(metadata + ": compression_format '" + format +
                "' is not supported (eva reads rosbag2's zstd compression)");
  }
  return mode == "none" ? "" : mode;
}

}  // namespace

void Ros2Bag::OpenFile(const std::string& path, bool keep_truncated) {
  if (!IsZstd(Head(path))) {
    files_.push_back(Open(path, keep_truncated, path));
    return;
  }
  // Compressed whole (compression_mode FILE): read from a decompressed copy.
  const std::string hint =
      " (the copy is as large as the decompressed file; TMPDIR sets where "
      "it is written)";
  decompressed_.push_back(
      std::make_unique<TemporaryFile>("eva-decompressed", path, "its decompressed copy"));
  std::error_code error;  // An unreadable file fails below, naming it.
  const uintmax_t size = fs::file_size(path, error);
  zstd_.DecompressFile(path, decompressed_.back()->path(), hint,
                       kMaxFileExpansion * (error ? 0 : size) + (1 << 20));
  files_.push_back(Open(decompressed_.back()->path(), keep_truncated, path));
  ++compressed_files_;
}

Ros2Bag::Ros2Bag(const std::string& path, bool keep_truncated) : path_(path) {
  if (fs::is_directory(path)) {
    const std::string metadata = (fs::path(path) / "metadata.yaml").string();
    if (!fs::is_regular_file(metadata)) {
      // rosbag2 writes metadata.yaml when it closes the bag: a recording
      // that was not closed has its storage files only.
      std::vector<std::string> files;
      std::error_code error;  // An unreadable folder lists none.
      for (fs::directory_iterator it(path, error), end; !error && it != end; it.increment(error)) {
        const std::string extension = it->path().extension().string();
        if (extension == ".mcap" || extension == ".db3") files.push_back(it->path().string());
      }
      std::sort(files.begin(), files.end());
      throw Error(path + ": a folder without metadata.yaml is not a ROS 2 bag" +
                  (files.empty() ? std::string()
                                 : " (rosbag2 writes it when it closes a recording: read the "
                                   "folder's storage files one by one, e.g. " +
                                       files.front() + ")"));
    }
    YAML::Node info;
    try {
      info = YAML::LoadFile(metadata)["rosbag2_bagfile_information"];
    } catch (const YAML::Exception& e) {
      throw Error(metadata + ": not valid YAML (" + std::string(e.what()) + ")");
    }
    if (!info || !info.IsMap() || !info["relative_file_paths"] ||
        !info["relative_file_paths"].IsSequence()) {
      throw Error(metadata + ": no rosbag2_bagfile_information.relative_file_paths");
    }
    metadata_compression_mode_ = CompressionMode(info, metadata);
    for (const YAML::Node& file : info["relative_file_paths"]) {
      const std::string name = file.IsScalar() ? file.as<std::string>() : std::string();
      const std::string full = (fs::path(path) / name).string();
      if (name.empty() || !fs::is_regular_file(full)) {
        throw Error(metadata + ": names the file '" + name + "', which is missing");
      }
      OpenFile(full, keep_truncated);
    }
    if (files_.empty()) throw Error(metadata + ": names no file");
  } else {
    OpenFile(path, keep_truncated);
  }
  for (const auto& f : files_) {
    for (const Ros2Topic& t : f->Topics()) topics_[t.name] = t;
  }
}

Ros2Bag::~Ros2Bag() = default;

std::vector<std::string> Ros2Bag::Truncations() const {
  std::vector<std::string> out;
  for (const auto& f : files_) {
    const std::string t = f->Truncation();
    if (t.empty()) continue;
    // A folder's files are named; a single file is the bag.
    out.push_back(f->path() == path_ ? t : fs::path(f->path()).filename().string() + " " + t);
  }
  return out;
}

std::string Ros2Bag::Compression() const {
  if (compressed_files_ > 0) {
    return "zstd, each file (" + std::to_string(compressed_files_) + " of " +
           std::to_string(files_.size()) + " decompressed into TMPDIR)";
  }
  if (metadata_compression_mode_ == "message" || compressed_messages_) {
    return "zstd, each message";
  }
  return "";
}

void Ros2Bag::ForEachMessage(
    const std::set<std::string>& topics,
    const std::function<void(const std::string&, int64_t, std::string_view)>& visit) {
  for (const auto& f : files_) {
    // Compressed messages per topic, in this file: all of a topic's in
    // compression_mode MESSAGE, so each message's number.
    std::map<std::string, int64_t> compressed;
    f->ForEach(topics, true, [&](const std::string& topic, int64_t t_ns, std::string_view data) {
      // A CDR message starts with 0, a zstd frame with its magic.
      if (!IsZstd(data)) return visit(topic, t_ns, data);
      const std::string where =
          f->path() + ": " + topic + " message " + std::to_string(++compressed[topic]);
      visit(topic, t_ns, zstd_.Decompress(data, where, kMaxMessageBytes));
    });
  }
}

std::vector<LogTopicInfo> Ros2Bag::TopicInfo() {
  std::map<std::string, LogTopicInfo> info;
  for (const auto& [name, t] : topics_) info[name] = {name, t.type, -1, 0, 0, 0.0, 0.0};
  compressed_messages_ = false;
  for (const auto& f : files_) {
    for (const auto& [topic, s] : f->Stats()) {
      compressed_messages_ = compressed_messages_ || s.compressed;
      LogTopicInfo& i = info[topic];
      const double first = 1e-9 * static_cast<double>(s.first_ns);
      const double last = 1e-9 * static_cast<double>(s.last_ns);
      if (i.count == 0 || first < i.first_s) i.first_s = first;
      if (i.count == 0 || last > i.last_s) i.last_s = last;
      i.count += s.count;
    }
  }
  std::vector<LogTopicInfo> out;
  for (auto& [name, i] : info) out.push_back(i);
  return out;
}

namespace {

// How `topic`'s messages are encoded: CDR (ROS 2; a sqlite3 bag's "cdr"),
// or ROS1's serialization (an MCAP file converted from a ROS1 bag). Other
// encodings (protobuf, JSON: Foxglove's) are an eva::Error naming the topic.
MessageEncoding EncodingOf(const std::string& path, const Ros2Bag& bag, const std::string& topic) {
  const auto it = bag.topics().find(topic);
  const std::string encoding = it == bag.topics().end() ? "" : it->second.serialization;
  if (encoding == "cdr" || encoding.empty()) return MessageEncoding::kCdr;
  if (encoding == "ros1") return MessageEncoding::kRos1;
  throw Error(path + ": the messages of " + topic + " are encoded '" + encoding +
              "'; eva reads cdr (ROS 2) and ros1 (a bag converted to MCAP)");
}

// The transforms of /tf and /tf_static (with or without their slash); none:
// an empty recording, or with `required` an error.
// *messages (when not null): the TF messages read.
TfRecording ReadTfRecording(const std::string& path, Ros2Bag& bag,
                            const std::map<std::string, std::string>& types, bool required,
                            int64_t* messages = nullptr) {
  TfRecording tf;
  const std::vector<std::string> names = TfTopics(path, types, required);
  const std::set<std::string> tf_topics(names.begin(), names.end());
  if (tf_topics.empty()) return tf;
  std::map<std::string, MessageEncoding> encodings;
  try {
    for (const std::string& topic : tf_topics) encodings[topic] = EncodingOf(path, bag, topic);
  } catch (const Error&) {
    if (required) throw;
    return tf;  // For log info: a TF eva cannot decode is not listed.
  }
  int64_t index = 0;
  bag.ForEachMessage(tf_topics, [&](const std::string& topic, int64_t, std::string_view data) {
    ++index;
    const bool fixed = GlobalTopicName(topic) == "/tf_static";
    for (const FrameTransform& t :
         DecodeCdrTfMessage(data, path + ": " + topic + " message " + std::to_string(index),
                            encodings.at(topic))) {
      (fixed ? tf.fixed : tf.dynamic).push_back(t);
    }
  });
  if (messages != nullptr) *messages = index;
  return tf;
}

// Each file of the bag cut short: a bad row after the `read` messages read
// (the bag is open, so skip_bad_rows is set).
void RejectTruncations(const Ros2Bag& bag, int64_t read, RowValidator* validator) {
  for (const std::string& t : bag.Truncations()) validator->Reject(read + 1, t);
}

std::map<std::string, std::string> TopicTypes(const Ros2Bag& bag) {
  std::map<std::string, std::string> types;
  for (const auto& [name, t] : bag.topics()) types[name] = t.type;
  return types;
}

}  // namespace

LogInfo Ros2BagInfo(const std::string& path) {
  Ros2Bag bag(path, /*keep_truncated=*/true);
  LogInfo info;
  for (const std::string& t : bag.Truncations()) info.info.emplace_back("truncated", t);
  info.topics = bag.TopicInfo();
  if (!bag.Compression().empty()) info.info.emplace_back("compression", bag.Compression());
  std::set<std::string> encodings;
  for (const auto& [name, t] : bag.topics()) {
    if (t.serialization != "cdr" && !t.serialization.empty()) encodings.insert(t.serialization);
  }
  if (!encodings.empty()) {
    std::string list;
    for (const std::string& e : encodings) list += (list.empty() ? "" : ", ") + e;
    info.info.emplace_back("message encodings other than cdr", list);
  }
  bool first = true;
  for (const LogTopicInfo& t : info.topics) {
    if (t.count == 0) continue;
    info.start_s = first ? t.first_s : std::min(info.start_s, t.first_s);
    info.end_s = first ? t.last_s : std::max(info.end_s, t.last_s);
    first = false;
  }
  info.tf_edges = TfEdges(ReadTfRecording(path, bag, TopicTypes(bag), false));
  return info;
}

Trajectory ReadRos2Bag(const std::string& path, const TrajectoryReadOptions& options,
                       RowValidator* validator, TrajectoryReadSummary* summary) {
  // A file cut short is an error, or with skip_bad_rows a bad row after the
  // messages read before the cut.
  Ros2Bag bag(path, options.skip_bad_rows);
  const std::map<std::string, std::string> types = TopicTypes(bag);
  // Frames other than ENU are PX4's, which only its own topics are in.
  const auto check_frame = [&](const std::string& type) {
    if (options.frame != "enu" && type != kPx4Odometry) {
      throw Error(path + ": --frame applies to PX4's logs (ULog files, px4_msgs topics: NED); " +
                  "the trajectory is read from " + type);
    }
  };
  return ReadBagTrajectory(
      path, types, options.topic, summary,
      [&] {
        check_frame("tf2_msgs/TFMessage");
        int64_t messages = 0;
        TfRecording tf = ReadTfRecording(path, bag, types, true, &messages);
        RejectTruncations(bag, messages, validator);
        return tf;
      },
      [&](const std::string& topic, const std::string& type) {
        // PX4's odometry: in its frames, converted as its ULog files are
        // (with frame "ned" kept); a NaN position (not set yet) is left out
        // and counted, as in ULog files.
        check_frame(type);
        const MessageEncoding encoding = EncodingOf(path, bag, topic);
        const bool px4 = type == kPx4Odometry;
        if (px4) summary->frame = options.frame;
        std::vector<LoggedPose> poses;
        int64_t index = 0;
        bag.ForEachMessage({topic}, [&](const std::string&, int64_t t_ns, std::string_view data) {
          ++index;
          try {
            LoggedPose logged{
                DecodeCdrPose(data, type, path + ": message " + std::to_string(index), encoding),
                1e-9 * static_cast<double>(t_ns), index};
            PoseMessage& m = logged.pose;
            if (px4 && m.position_m.hasNaN()) {
              ++summary->unset_samples;
              return;
            }
            // (A non-finite or zero attitude is left for PoseTrajectory to
            // reject.)
            if (px4 && options.frame == "enu" && m.orientation.coeffs().allFinite() &&
                m.orientation.norm() >= 1e-6) {
              Px4NedToEnu(&m.position_m, &m.velocity_mps, &m.orientation);
            }
            poses.push_back(std::move(logged));
          } catch (const Error& e) {
            validator->Reject(index, e.what());
          }
        });
        RejectTruncations(bag, index, validator);
        Trajectory trajectory = PoseTrajectory(std::move(poses), type, validator,
                                               px4 ? &summary->estimator_resets : nullptr);
        const std::string twist = type == kPoseStamped ? TwistTopicFor(types, topic) : "";
        if (!twist.empty()) {
          const MessageEncoding twist_encoding = EncodingOf(path, bag, twist);
          std::vector<StampedVelocity> twists;
          int64_t number = 0;
          bag.ForEachMessage({twist}, [&](const std::string&, int64_t t_ns, std::string_view data) {
            try {
              StampedVelocity v =
                  DecodeCdrTwist(data, path + ": " + twist + " message " + std::to_string(++number),
                                 twist_encoding);
              if (v.stamp_s == 0.0) v.stamp_s = 1e-9 * static_cast<double>(t_ns);
              twists.push_back(v);
            } catch (const Error&) {
              // As a non-finite twist: ignored (the velocity is then derived
              // unless every pose has another).
            }
          });
          if (AddTwistVelocities(std::move(twists), &trajectory)) summary->velocity_topic = twist;
        }
        return trajectory;
      });
}

}  // namespace eva::internal
