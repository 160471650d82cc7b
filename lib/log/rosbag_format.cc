// ROS1 bags through Debian's rosbag_storage (no ROS master, no roscpp).
#include <bzlib.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <roslz4/lz4s.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "eva/common/error.h"
#include "log/log_formats.h"
#include "log/pose_messages.h"
#include "log/topic_name.h"

namespace eva::internal {
namespace {

constexpr char kOdometry[] = "nav_msgs/Odometry";
constexpr char kPose[] = "geometry_msgs/PoseStamped";
constexpr char kPoseWithCovariance[] = "geometry_msgs/PoseWithCovarianceStamped";
constexpr char kTwist[] = "geometry_msgs/TwistStamped";

std::string Namespace(const std::string& topic) {
  const auto slash = topic.rfind('/');
  return slash == std::string::npos ? "" : topic.substr(0, slash);
}

// The stamp of a message: its header's, or the bag's receive time when the
// header has none.
double StampOf(const ros::Time& header, const ros::Time& received) {
  return header.isZero() ? received.toSec() : header.toSec();
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Checks the records rosbag_storage reads (format 2.0: "#ROSBAG V2.0\n",
// records of [u32 header length][header][u32 data length][data]; the file
// header gives index_pos, conn_count and chunk_count; at index_pos come the
// connection and chunk-info records; each chunk info points to a chunk,
// followed by one index record per connection in it) before it does:
// rosbag_storage trusts every length and offset it reads, so a corrupt one
// made it ask for gigabytes or read past its buffers (found by fuzz_rosbag).
// Every length read must fit in the file (or in its chunk); a chunk is
// decompressed as rosbag would (none, bz2, lz4) to its stated size, at most
// kMaxChunkBytes, and walked record by record; every index entry must point
// at the start of a record of its chunk. Real bags may hold unused bytes
// between top-level records, so the file itself is not walked end to end.
constexpr uint64_t kMaxHeaderBytes = 64u << 20;
constexpr uint64_t kMaxChunkBytes = 1u << 30;

uint64_t ReadLittleEndian(const std::string& bytes, size_t at, int width) {
  uint64_t v = 0;
  for (int i = width - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// What records are read from: the file, or a chunk's bytes in memory.
class ByteSource {
 public:
  ByteSource(std::ifstream* file, uint64_t size) : file_(file), size_(size) {}
  // `chunk_at`: where the chunk's record is in the file.
  ByteSource(const std::string* bytes, uint64_t chunk_at)
      : bytes_(bytes), size_(bytes->size()), chunk_at_(chunk_at) {}
  uint64_t size() const { return size_; }
  // Where byte `at` is, for messages.
  std::string Place(uint64_t at) const {
    const std::string place = "record at byte " + std::to_string(at);
    if (bytes_ == nullptr) return place;
    return place + " of the chunk at byte " + std::to_string(chunk_at_) + ", uncompressed";
  }
  // Bytes [at, at + n), which the caller has checked lie within size().
  std::string Bytes(uint64_t at, uint64_t n) const {
    if (bytes_ != nullptr) return bytes_->substr(at, n);
    std::string out(n, '\0');
    file_->seekg(static_cast<std::streamoff>(at));
    file_->read(&out[0], static_cast<std::streamsize>(n));
    return out;
  }

 private:
  std::ifstream* file_ = nullptr;
  const std::string* bytes_ = nullptr;
  uint64_t size_ = 0;
  uint64_t chunk_at_ = 0;
};

class BagChecker {
 public:
  explicit BagChecker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    in_.seekg(0, std::ios::end);
    file_size_ = static_cast<uint64_t>(in_.tellg());
  }

  void Check() {
    const ByteSource file(&in_, file_size_);
    if (file_size_ < 13 || file.Bytes(0, 13) != "#ROSBAG V2.0\n") {
      throw Error(path_ + ": not a ROS1 bag (no '#ROSBAG V2.0' line)");
    }
    const Record header = Read(file, 13, file_size_);
    const uint64_t index_pos = Number(header, "index_pos", 8);
    const uint64_t connections = Number(header, "conn_count", 4);
    const uint64_t chunks = Number(header, "chunk_count", 4);
    uint64_t at = index_pos;
    for (uint64_t k = 0; k < connections + chunks; ++k) {
      const Record r = Read(file, at, file_size_);
      if (k >= connections) {
        // The chunk, then one index record per connection in it.
        std::vector<uint64_t> record_starts;
        uint64_t index = CheckChunk(file, Number(r, "chunk_pos", 8), &record_starts);
        const uint64_t indexed = Number(r, "count", 4);
        for (uint64_t c = 0; c < indexed; ++c) {
          const Record entries = Read(file, index, file_size_);
          CheckIndexEntries(file, entries, record_starts);
          index = entries.end;
        }
      }
      at = r.end;
    }
  }

 private:
  struct Record {
    std::string place;  // ByteSource::Place of its start.
    uint64_t at = 0, data_at = 0, data_length = 0, end = 0;
    std::map<std::string, std::string> fields;
  };

  [[noreturn]] void Fail(const std::string& place, const std::string& why) const {
    throw Error(path_ + ": not a readable ROS1 bag (" + place + ": " + why + ")");
  }

  // The record at `at` of `source`, which must end by `end`.
  Record Read(const ByteSource& source, uint64_t at, uint64_t end) const {
    Record r;
    r.place = source.Place(at);
    r.at = at;
    if (at > end || end - at < 8) Fail(r.place, "truncated");
    const uint64_t header_length = ReadLittleEndian(source.Bytes(at, 4), 0, 4);
    if (header_length > end - at - 8 || header_length > kMaxHeaderBytes) {
      Fail(r.place, "header length " + std::to_string(header_length) + " beyond the data");
    }
    const std::string header = source.Bytes(at + 4, header_length);
    r.data_at = at + 8 + header_length;
    r.data_length = ReadLittleEndian(source.Bytes(at + 4 + header_length, 4), 0, 4);
    if (r.data_length > end - r.data_at) {
      Fail(r.place, "data length " + std::to_string(r.data_length) + " beyond the data");
    }
    r.end = r.data_at + r.data_length;
    r.fields = Fields(r.place, header);
    const auto op = r.fields.find("op");
    if (op != r.fields.end() && op->second == std::string(1, '\x07')) {
      // A connection record's data is a header too (topic, type, ...).
      if (r.data_length > kMaxHeaderBytes) Fail(r.place, "connection header too long");
      Fields(r.place, source.Bytes(r.data_at, r.data_length));
    }
    return r;
  }

  // The [u32 length][name=value] fields of a header, which they must fill
  // exactly (ros::Header::parse trusts every length it reads).
  std::map<std::string, std::string> Fields(const std::string& place,
                                            const std::string& header) const {
    std::map<std::string, std::string> fields;
    size_t f = 0;
    while (f + 4 <= header.size()) {
      const uint64_t length = ReadLittleEndian(header, f, 4);
      if (length > header.size() - f - 4) Fail(place, "header field beyond the header");
      const std::string field = header.substr(f + 4, length);
      const size_t eq = field.find('=');
      if (eq != std::string::npos) fields[field.substr(0, eq)] = field.substr(eq + 1);
      f += 4 + length;
    }
    if (f != header.size()) Fail(place, "header fields do not fill the header");
    return fields;
  }

  uint64_t Number(const Record& r, const std::string& name, int width) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end() || it->second.size() != static_cast<size_t>(width)) {
      Fail(r.place, "no " + name + " field");
    }
    return ReadLittleEndian(it->second, 0, width);
  }

  // An index record's entries (u64 time, u32 offset) must each point at a
  // record of its chunk (rosbag parses a message record at each offset).
  void CheckIndexEntries(const ByteSource& file, const Record& r,
                         const std::vector<uint64_t>& record_starts) const {
    const uint64_t count = Number(r, "count", 4);
    if (r.data_length != count * 12) Fail(r.place, "index entries do not fill the record");
    const std::string data = file.Bytes(r.data_at, r.data_length);
    for (uint64_t e = 0; e < count; ++e) {
      if (!std::binary_search(record_starts.begin(), record_starts.end(),
                              ReadLittleEndian(data, e * 12 + 8, 4))) {
        Fail(r.place, "index entry not at a record of its chunk");
      }
    }
  }

  // A chunk's bytes, uncompressed, as rosbag reads them.
  std::string ChunkBytes(const ByteSource& file, const Record& chunk) const {
    const auto compression = chunk.fields.find("compression");
    if (compression == chunk.fields.end()) Fail(chunk.place, "chunk without compression");
    const uint64_t size = Number(chunk, "size", 4);
    std::string data = file.Bytes(chunk.data_at, chunk.data_length);
    if (compression->second == "none") {
      if (size != chunk.data_length) Fail(chunk.place, "chunk size differs from its data");
      return data;
    }
    if (size > kMaxChunkBytes) {
      Fail(chunk.place, "chunk of " + std::to_string(size) + " bytes uncompressed");
    }
    std::string out(size, '\0');
    unsigned int out_size = static_cast<unsigned int>(size);
    bool ok = false;
    if (compression->second == "bz2") {
      ok = BZ2_bzBuffToBuffDecompress(&out[0], &out_size, &data[0],
                                      static_cast<unsigned int>(data.size()), 0, 0) == BZ_OK;
    } else if (compression->second == "lz4") {
      ok = roslz4_buffToBuffDecompress(&data[0], static_cast<unsigned int>(data.size()), &out[0],
                                       &out_size) == ROSLZ4_OK;
    } else {
      Fail(chunk.place, "unknown chunk compression '" + compression->second + "'");
    }
    if (!ok || out_size != size) {
      Fail(chunk.place, compression->second + " chunk that does not decompress to its size");
    }
    return out;
  }

  // Walks the chunk at `at`; *record_starts: the offsets of its records (in
  // its uncompressed bytes), increasing. Returns where its index records start.
  uint64_t CheckChunk(const ByteSource& file, uint64_t at,
                      std::vector<uint64_t>* record_starts) const {
    const Record chunk = Read(file, at, file_size_);
    const std::string bytes = ChunkBytes(file, chunk);
    const ByteSource inner(&bytes, at);
    for (uint64_t offset = 0; offset < bytes.size();) {
      record_starts->push_back(offset);
      offset = Read(inner, offset, bytes.size()).end;
    }
    return chunk.end;
  }

  std::string path_;
  mutable std::ifstream in_;
  uint64_t file_size_ = 0;
};

}  // namespace

namespace {

// Opens a bag after checking it (BagChecker); throws eva::Error naming it.
void Open(const std::string& path, rosbag::Bag* bag) {
  BagChecker(path).Check();
  try {
    bag->open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable ROS1 bag (" + std::string(e.what()) + ")");
  }
}

// Runs `read` on an open bag, turning rosbag's exceptions into eva::Error.
template <typename Read>
auto Guard(const std::string& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const rosbag::BagException& e) {
    throw Error(path + ": corrupt or truncated ROS1 bag (" + std::string(e.what()) + ")");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // A message that does not deserialize (ros::serialization's stream
    // overrun, found by fuzz_rosbag).
    throw Error(path + ": corrupt ROS1 bag message (" + std::string(e.what()) + ")");
  }
}

template <typename Pose>
void SetPose(const Pose& pose, PoseMessage* m) {
  m->position_m = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  m->orientation = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                      pose.orientation.z);
}

// The message as a pose, or false when it does not decode as `type`.
bool Decode(const rosbag::MessageInstance& instance, const std::string& type, PoseMessage* m) {
  if (type == kOdometry) {
    const auto msg = instance.instantiate<nav_msgs::Odometry>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose.pose, m);
    const auto& l = msg->twist.twist.linear;
    m->velocity_mps = Eigen::Vector3d(l.x, l.y, l.z);  // The child (body) frame.
    m->has_velocity = true;
  } else if (type == kPose) {
    const auto msg = instance.instantiate<geometry_msgs::PoseStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose, m);
  } else if (type == kPoseWithCovariance) {
    const auto msg = instance.instantiate<geometry_msgs::PoseWithCovarianceStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    SetPose(msg->pose.pose, m);
  } else {
    const auto msg = instance.instantiate<geometry_msgs::TransformStamped>();
    if (!msg) return false;
    m->stamp_s = msg->header.stamp.toSec();
    const auto& t = msg->transform;
    m->position_m = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
    m->orientation = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  }
  return true;
}

std::map<std::string, std::string> Topics(rosbag::Bag& bag) {
  std::map<std::string, std::string> types;  // Topic -> message type.
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  return types;
}

// The transforms of /tf and /tf_static (either name with or without its
// slash); none: an empty recording, or with `required` an error.
TfRecording ReadTfRecording(const std::string& path, rosbag::Bag& bag,
                            const std::map<std::string, std::string>& types, bool required) {
  TfRecording tf;
  const std::vector<std::string> topics = TfTopics(path, types, required);
  if (topics.empty()) return tf;
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    const bool fixed = GlobalTopicName(m.getTopic()) == "/tf_static";
    for (const geometry_msgs::TransformStamped& t : msg->transforms) {
      FrameTransform f;
      f.stamp_s = t.header.stamp.toSec();
      f.parent = t.header.frame_id;
      f.child = t.child_frame_id;
      const auto& x = t.transform;
      f.translation = Eigen::Vector3d(x.translation.x, x.translation.y, x.translation.z);
      f.rotation = Eigen::Quaterniond(x.rotation.w, x.rotation.x, x.rotation.y, x.rotation.z);
      (fixed ? tf.fixed : tf.dynamic).push_back(f);
    }
  }
  return tf;
}

// PoseStamped: the velocity of a TwistStamped topic in the same namespace,
// when it has one at every pose's stamp (within 1 ms).
void AddTwistTopic(rosbag::Bag& bag, const std::map<std::string, std::string>& types,
                   const std::string& chosen, Trajectory* trajectory,
                   TrajectoryReadSummary* summary) {
  std::vector<std::string> twists;
  for (const auto& [name, type] : types) {
    if (type == kTwist && Namespace(name) == Namespace(chosen)) twists.push_back(name);
  }
  if (twists.size() != 1 || trajectory->samples.empty()) return;
  std::vector<std::pair<double, Eigen::Vector3d>> v;
  rosbag::View twist_view(bag, rosbag::TopicQuery(twists[0]));
  for (const rosbag::MessageInstance& m : twist_view) {
    const auto msg = m.instantiate<geometry_msgs::TwistStamped>();
    if (!msg) continue;
    const auto& l = msg->twist.linear;
    const Eigen::Vector3d vel(l.x, l.y, l.z);
    if (Finite(vel)) v.emplace_back(StampOf(msg->header.stamp, m.getTime()), vel);
  }
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> matched;
  for (const TrajectorySample& s : trajectory->samples) {
    const auto lo = std::lower_bound(v.begin(), v.end(), s.t_s - 1e-3,
                                     [](const auto& a, double t) { return a.first < t; });
    if (lo == v.end() || lo->first > s.t_s + 1e-3) return;
    matched.push_back(lo->second);
  }
  for (size_t k = 0; k < matched.size(); ++k) trajectory->samples[k].velocity_mps = matched[k];
  trajectory->has_velocity = true;
  trajectory->velocity_source = "logged";
  summary->velocity_topic = twists[0];
}

}  // namespace

Trajectory ReadBag(const std::string& path, const TrajectoryReadOptions& options,
                   RowValidator* validator, TrajectoryReadSummary* summary) {
  rosbag::Bag bag;
  Open(path, &bag);
  return Guard(path, [&] {
    const std::map<std::string, std::string> types = Topics(bag);
    Trajectory trajectory = ReadBagTrajectory(
        path, types, options.topic, summary,
        [&] { return ReadTfRecording(path, bag, types, true); },
        [&](const std::string& topic, const std::string& type) {
          std::vector<LoggedPose> poses;
          rosbag::View view(bag, rosbag::TopicQuery(topic));
          int64_t index = 0;
          for (const rosbag::MessageInstance& m : view) {
            ++index;
            PoseMessage pose;
            if (Decode(m, type, &pose)) {
              poses.push_back({pose, m.getTime().toSec(), index});
            } else {
              validator->Reject(index, "cannot decode the message");
            }
          }
          Trajectory t = PoseTrajectory(std::move(poses), type, validator);
          if (type == kPose) AddTwistTopic(bag, types, topic, &t, summary);
          return t;
        });
    bag.close();
    return trajectory;
  });
}

LogInfo BagInfo(const std::string& path) {
  rosbag::Bag bag;
  Open(path, &bag);
  return Guard(path, [&] {
    LogInfo info;
    bool first = true;
    for (const auto& [name, type] : Topics(bag)) {
      rosbag::View view(bag, rosbag::TopicQuery(name));
      LogTopicInfo t;
      t.name = name;
      t.type = type;
      t.count = static_cast<int64_t>(view.size());
      if (t.count > 0) {
        t.first_s = view.getBeginTime().toSec();
        t.last_s = view.getEndTime().toSec();
        info.start_s = first ? t.first_s : std::min(info.start_s, t.first_s);
        info.end_s = first ? t.last_s : std::max(info.end_s, t.last_s);
        first = false;
      }
      info.topics.push_back(t);
    }
    info.tf_edges = TfEdges(ReadTfRecording(path, bag, Topics(bag), false));
    return info;
  });
}

void WriteBag(const std::string& path, const Trajectory& trajectory, const std::string& topic) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    uint32_t seq = 0;
    for (const TrajectorySample& s : trajectory.samples) {
      nav_msgs::Odometry msg;
      msg.header.seq = seq++;
      // ros::Time cannot hold negative times; eva's flights start at 0.
      msg.header.stamp = ros::Time(std::max(s.t_s, 0.0));
      msg.header.frame_id = "world";
      msg.child_frame_id = "base_link";
      msg.pose.pose.position.x = s.position_m.x();
      msg.pose.pose.position.y = s.position_m.y();
      msg.pose.pose.position.z = s.position_m.z();
      msg.pose.pose.orientation.w = s.orientation.w();
      msg.pose.pose.orientation.x = s.orientation.x();
      msg.pose.pose.orientation.y = s.orientation.y();
      msg.pose.pose.orientation.z = s.orientation.z();
      const Eigen::Vector3d body_velocity = s.orientation.conjugate() * s.velocity_mps;
      msg.twist.twist.linear.x = body_velocity.x();
      msg.twist.twist.linear.y = body_velocity.y();
      msg.twist.twist.linear.z = body_velocity.z();
      // A bag's receive times must be positive.
      bag.write(topic, ros::Time(std::max(s.t_s, 0.0) + 1e-9 * seq), msg);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw Error(path + ": cannot write the bag (" + e.what() + ")");
  }
}

}  // namespace eva::internal
