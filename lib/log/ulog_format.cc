// The trajectory in a PX4 ULog file, and what `eva log info` shows of one.
//
// Positions come from the topic asked for (NAME[:INSTANCE]; default
// vehicle_local_position, instance 0): its x, y, z fields or a position[3]
// array; velocities, as logged, from vx, vy, vz or velocity[3]. The attitude
// is the topic's own q[4] when it has one (vehicle_odometry), else
// vehicle_attitude's, interpolated (slerp) at each position stamp (clamped
// to its span). Timestamps are microseconds on the autopilot's clock.
//
// Frames: PX4's local frame is NED (x north, y east, z down) and its body
// frame FRD; eva's world is ENU and its body frame FLU. With frame "enu"
// (default) they are converted (px4_frames.h); with "ned" everything stays
// as PX4 logs it. vehicle_odometry's
// velocity in the body frame (velocity_frame 3) is rotated into the local
// frame first.
#include <cmath>
#include <cstdio>

#include "eva/common/error.h"
#include "log/log_formats.h"
#include "log/px4_frames.h"
#include "log/ulog.h"

namespace eva::internal {
namespace {

// Fields named `a`, `b`, `c` or, else, `array[0..2]`; null when absent.
bool Triple(const UlogSeries& s, const char* a, const char* b, const char* c, const char* array,
            const UlogField* out[3]) {
  out[0] = s.Field(a);
  out[1] = s.Field(b);
  out[2] = s.Field(c);
  if (out[0] && out[1] && out[2]) return true;
  for (int k = 0; k < 3; ++k) out[k] = s.Field(std::string(array) + "[" + std::to_string(k) + "]");
  return out[0] && out[1] && out[2];
}

bool Quaternion(const UlogSeries& s, const UlogField* out[4]) {
  for (int k = 0; k < 4; ++k) out[k] = s.Field("q[" + std::to_string(k) + "]");
  return out[0] && out[1] && out[2] && out[3];
}

Eigen::Quaterniond QuaternionAt(const UlogSeries& s, size_t i, const UlogField* q[4]) {
  return Eigen::Quaterniond(s.Value(i, *q[0]), s.Value(i, *q[1]), s.Value(i, *q[2]),
                            s.Value(i, *q[3]));
}

// The attitude series (vehicle_attitude) interpolated at t (microseconds).
class AttitudeTrack {
 public:
  AttitudeTrack(const UlogSeries* s) : s_(s) {
    if (s_ != nullptr && !Quaternion(*s_, q_)) s_ = nullptr;
    if (s_ != nullptr && s_->count() == 0) s_ = nullptr;
  }
  bool ok() const { return s_ != nullptr; }
  Eigen::Quaterniond At(uint64_t t) {
    const size_t n = s_->count();
    while (next_ < n && s_->Timestamp(next_) < t) ++next_;
    if (next_ == 0) return QuaternionAt(*s_, 0, q_).normalized();
    if (next_ == n) return QuaternionAt(*s_, n - 1, q_).normalized();
    const double t0 = static_cast<double>(s_->Timestamp(next_ - 1));
    const double t1 = static_cast<double>(s_->Timestamp(next_));
    const double f = t1 > t0 ? (static_cast<double>(t) - t0) / (t1 - t0) : 0.0;
    return QuaternionAt(*s_, next_ - 1, q_)
        .normalized()
        .slerp(f, QuaternionAt(*s_, next_, q_).normalized());
  }

 private:
  const UlogSeries* s_;
  const UlogField* q_[4] = {};
  size_t next_ = 0;  // Positions come in time order: the search moves forward.
};

// The topics that hold samples, with their counts (subscriptions that were
// never written are left out, as pyulog's ulog_info leaves them out).
std::string SeriesList(const UlogFile& f) {
  std::string s;
  for (const UlogSeries& x : f.series) {
    if (x.count() == 0) continue;
    s += (s.empty() ? "" : ", ") + x.name + ":" + std::to_string(x.multi_id) + " (" +
         std::to_string(x.count()) + ")";
  }
  return s;
}

}  // namespace

Trajectory ReadUlogTrajectory(const std::string& path, const TrajectoryReadOptions& options,
                              RowValidator* validator, TrajectoryReadSummary* summary) {
  if (options.frame != "enu" && options.frame != "ned") {
    throw Error(path + ": --frame '" + options.frame + "' is neither enu nor ned");
  }
  const UlogFile file = ReadUlog(path, options.skip_bad_rows);
  std::string name = options.topic.empty() ? "vehicle_local_position" : options.topic;
  int instance = 0;
  const size_t colon = name.find(':');
  if (colon != std::string::npos) {
    try {
      size_t used = 0;
      instance = std::stoi(name.substr(colon + 1), &used);
      if (used != name.size() - colon - 1 || instance < 0) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw Error(path + ": '" + name + "': the instance after ':' must be a number");
    }
    name = name.substr(0, colon);
  }
  const UlogSeries* s = FindUlogSeries(file, name, instance);
  if (s == nullptr) {
    throw Error(path + ": no topic '" + name + ":" + std::to_string(instance) +
                "' in the ULog file; topics with samples: " + SeriesList(file));
  }
  if (s->count() == 0) {
    throw Error(path + ": the topic '" + name + ":" + std::to_string(instance) +
                "' is subscribed but has no samples; topics with samples: " + SeriesList(file));
  }
  const UlogField* p[3] = {};
  if (!Triple(*s, "x", "y", "z", "position", p)) {
    throw Error(path + ": topic '" + name + "' has no position (x, y, z or position[3])");
  }
  const UlogField* v[3] = {};
  const bool velocity = Triple(*s, "vx", "vy", "vz", "velocity", v);
  const UlogField* q[4] = {};
  const bool own_attitude = Quaternion(*s, q);
  AttitudeTrack attitude(own_attitude ? nullptr : FindUlogSeries(file, "vehicle_attitude", 0));
  const UlogField* velocity_frame = s->Field("velocity_frame");
  const bool enu = options.frame == "enu";
  summary->topic = name + ":" + std::to_string(instance);
  summary->message_type = "ulog";
  summary->frame = options.frame;
  if (file.truncated) {
    validator->Reject(static_cast<int64_t>(s->count()) + 1, "the file is cut short here");
  }

  // PX4 writes NaN for what is not set: setpoints of the axes not under
  // position control, estimates before their first fix. Such samples are
  // dropped and counted (not bad rows); a velocity NaN in any sample that is
  // kept makes the velocity unlogged (derived from the positions instead).
  const auto position_at = [&](size_t i) {
    return Eigen::Vector3d(s->Value(i, *p[0]), s->Value(i, *p[1]), s->Value(i, *p[2]));
  };
  const auto velocity_at = [&](size_t i) {
    return Eigen::Vector3d(s->Value(i, *v[0]), s->Value(i, *v[1]), s->Value(i, *v[2]));
  };
  bool logged_velocity = velocity;
  for (size_t i = 0; i < s->count() && logged_velocity; ++i) {
    if (position_at(i).allFinite() && !velocity_at(i).allFinite()) logged_velocity = false;
  }

  Trajectory trajectory;
  trajectory.has_orientation = own_attitude || attitude.ok();
  trajectory.has_velocity = logged_velocity;
  if (logged_velocity) trajectory.velocity_source = "logged";
  for (size_t i = 0; i < s->count(); ++i) {
    const int64_t row = static_cast<int64_t>(i) + 1;
    const uint64_t t_us = s->Timestamp(i);
    TrajectorySample sample;
    sample.t_s = 1e-6 * static_cast<double>(t_us);
    Eigen::Vector3d position = position_at(i);
    if (std::isnan(position.x()) || std::isnan(position.y()) || std::isnan(position.z())) {
      ++summary->unset_samples;
      continue;
    }
    const Eigen::Vector3d vel = logged_velocity ? velocity_at(i) : Eigen::Vector3d::Zero();
    Eigen::Quaterniond att = Eigen::Quaterniond::Identity();
    if (own_attitude) att = QuaternionAt(*s, i, q);
    if (attitude.ok()) att = attitude.At(t_us);
    if (!position.allFinite() || !vel.allFinite() || !std::isfinite(att.norm())) {
      validator->Reject(row, "an infinite value in '" + name + "'");
      continue;
    }
    if (trajectory.has_orientation && att.norm() < 1e-6) {
      validator->Reject(row, "the attitude quaternion is zero");
      continue;
    }
    att.normalize();
    Eigen::Vector3d world_vel = vel;
    if (velocity_frame != nullptr && s->Value(i, *velocity_frame) == 3) world_vel = att * vel;
    if (enu) Px4NedToEnu(&position, &world_vel, &att);
    sample.position_m = position;
    sample.velocity_mps = world_vel;
    sample.orientation = att;
    if (!validator->AcceptStamp(row, static_cast<long double>(t_us), sample.t_s)) continue;
    trajectory.samples.push_back(sample);
  }
  return trajectory;
}

LogInfo UlogInfo(const std::string& path) {
  const UlogFile file = ReadUlog(path, /*keep_truncated=*/true);
  LogInfo info;
  info.path = path;
  info.format = "ulog";
  info.start_s = 1e-6 * static_cast<double>(file.start_us);
  info.end_s = 1e-6 * static_cast<double>(file.last_us);
  for (const UlogSeries& s : file.series) {
    if (s.count() == 0) continue;  // Subscribed, never logged (pyulog lists none of these).
    LogTopicInfo t;
    t.name = s.name;
    t.multi_id = s.multi_id;
    t.message_size = static_cast<int64_t>(s.sample_size);
    t.count = static_cast<int64_t>(s.count());
    if (t.count > 0) {
      t.first_s = 1e-6 * static_cast<double>(s.Timestamp(0));
      t.last_s = 1e-6 * static_cast<double>(s.Timestamp(s.count() - 1));
    }
    info.topics.push_back(t);
  }
  std::sort(info.topics.begin(), info.topics.end(),
            [](const LogTopicInfo& a, const LogTopicInfo& b) {
              return a.name + std::to_string(a.multi_id) < b.name + std::to_string(b.multi_id);
            });
  for (const auto& [key, value] : file.info) info.info.emplace_back(key, value);
  for (const UlogDropout& d : file.dropouts) info.dropouts_ms.push_back(d.duration_ms);
  for (const UlogLoggedString& m : file.logged) {
    info.messages.push_back(ClockText(1e-6 * static_cast<double>(m.timestamp_us)) + " " +
                            UlogLevelName(m.level) + ": " + m.text);
  }
  info.parameters = static_cast<int64_t>(file.parameters.size());
  info.corrupt_messages = file.corrupt_messages;
  if (file.truncated) info.info.emplace_back("truncated", "yes");
  return info;
}

}  // namespace eva::internal

namespace eva {

std::string ClockText(double t_s) {
  if (std::isnan(t_s)) return "?";
  // A ULog's times are at most 2^64 us (1.8e13 s): whole seconds fit in int64.
  const double magnitude = std::min(std::abs(t_s), 9.0e18);
  const auto total = static_cast<long long>(magnitude);
  char s[48];
  std::snprintf(s, sizeof(s), "%s%lld:%02lld:%02lld", t_s < 0 ? "-" : "", total / 3600,
                total / 60 % 60, total % 60);
  return s;
}

}  // namespace eva
