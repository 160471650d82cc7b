// The trajectory in a PX4 ULog file, and what `eva log info` shows of one.
//
// Positions come from the topic asked for (NAME[:INSTANCE]; default
// vehicle_local_position, instance 0): its x, y, z fields or a position[3]
// array; velocities, as logged, from vx, vy, vz or velocity[3]. The attitude
// is the topic's own q[4] when it has one (vehicle_odometry), else
// vehicle_attitude's, interpolated (slerp) at each position stamp (clamped
// to its span). Timestamps are microseconds on the autopilot's clock.
//
// The estimator's flags (vehicle_local_position): samples with xy_valid or
// z_valid false are dropped and counted (invalid_samples), unless
// keep_invalid_estimates; v_xy_valid or v_z_valid false at a kept sample
// makes the velocity unlogged. A change of xy_reset_counter or
// z_reset_counter between two kept samples is an estimator reset, reported
// with its delta_xy or delta_z (vehicle_odometry's reset_counter: one
// without its jump); the positions stay as logged.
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
#include "log_formats.h"
#include "px4_frames.h"
#include "ulog.h"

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

// PX4's flags on an estimate (vehicle_local_position and its _groundtruth
// twin; fields a topic lacks count as set): whether the estimator stood by
// a sample's position and velocity, and where it reset its position
// (vehicle_odometry's reset_counter: a reset in any dimension, its jump not
// logged).
class EstimateFlags {
 public:
  explicit EstimateFlags(const UlogSeries& s)
      : s_(s),
        xy_valid_(s.Field("xy_valid")),
        z_valid_(s.Field("z_valid")),
        v_xy_valid_(s.Field("v_xy_valid")),
        v_z_valid_(s.Field("v_z_valid")),
        xy_resets_(s.Field("xy_reset_counter")),
        z_resets_(s.Field("z_reset_counter")),
        any_resets_(s.Field("reset_counter")),
        delta_xy_{s.Field("delta_xy[0]"), s.Field("delta_xy[1]")},
        delta_z_(s.Field("delta_z")) {}

  bool HorizontalValid(size_t i) const { return Set(xy_valid_, i); }
  bool VerticalValid(size_t i) const { return Set(z_valid_, i); }
  bool VelocityValid(size_t i) const { return Set(v_xy_valid_, i) && Set(v_z_valid_, i); }

  // The resets between the samples `before` and `i` (PX4's counters, uint8,
  // wrap at 256), their jumps (the last reset's, as logged) in ENU or, with
  // `enu` false, in PX4's NED.
  void AddResets(size_t before, size_t i, bool enu, std::vector<EstimatorReset>* out) const {
    const double t_s = 1e-6 * static_cast<double>(s_.Timestamp(i));
    const auto add = [&](const char* axes, const Eigen::Vector3d& delta_ned) {
      out->push_back({t_s, axes, enu ? Px4NedVectorToEnu(delta_ned) : delta_ned});
    };
    if (Counter(xy_resets_, i) != Counter(xy_resets_, before)) {
      add("xy", Eigen::Vector3d(Value(delta_xy_[0], i), Value(delta_xy_[1], i), 0));
    }
    if (Counter(z_resets_, i) != Counter(z_resets_, before)) {
      add("z", Eigen::Vector3d(0, 0, Value(delta_z_, i)));
    }
    if (Counter(any_resets_, i) != Counter(any_resets_, before)) {  // Its jump is not logged.
      add("any", Eigen::Vector3d::Constant(std::nan("")));
    }
  }

 private:
  bool Set(const UlogField* f, size_t i) const { return f == nullptr || s_.Value(i, *f) != 0; }
  double Counter(const UlogField* f, size_t i) const { return f == nullptr ? 0 : s_.Value(i, *f); }
  double Value(const UlogField* f, size_t i) const {
    return f == nullptr ? std::nan("") : s_.Value(i, *f);
  }

  const UlogSeries& s_;
  const UlogField *xy_valid_, *z_valid_, *v_xy_valid_, *v_z_valid_;
  const UlogField *xy_resets_, *z_resets_, *any_resets_;
  const UlogField* delta_xy_[2];
  const UlogField* delta_z_;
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
  // dropped and counted (not bad rows), and so are the estimates PX4 marked
  // invalid (xy_valid, z_valid: its x and y are frozen or drifting without a
  // horizontal fix) unless asked to keep them. A velocity NaN, or marked
  // invalid, in any sample that is kept makes the velocity unlogged (derived
  // from the positions instead).
  const EstimateFlags flags(*s);
  const bool keep_invalid = options.keep_invalid_estimates;
  const auto position_at = [&](size_t i) {
    return Eigen::Vector3d(s->Value(i, *p[0]), s->Value(i, *p[1]), s->Value(i, *p[2]));
  };
  const auto velocity_at = [&](size_t i) {
    return Eigen::Vector3d(s->Value(i, *v[0]), s->Value(i, *v[1]), s->Value(i, *v[2]));
  };
  const auto valid_position = [&](size_t i) {
    return keep_invalid || (flags.HorizontalValid(i) && flags.VerticalValid(i));
  };
  bool logged_velocity = velocity;
  for (size_t i = 0; i < s->count() && logged_velocity; ++i) {
    if (!position_at(i).allFinite() || !valid_position(i)) continue;
    if (!velocity_at(i).allFinite() || !(keep_invalid || flags.VelocityValid(i))) {
      logged_velocity = false;
    }
  }
  int64_t horizontal_invalid = 0, vertical_invalid = 0;
  size_t last_kept = s->count();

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
    if (!valid_position(i)) {
      ++summary->invalid_samples;
      horizontal_invalid += !flags.HorizontalValid(i);
      vertical_invalid += !flags.VerticalValid(i);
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
    if (last_kept < s->count()) flags.AddResets(last_kept, i, enu, &summary->estimator_resets);
    last_kept = i;
  }
  if (trajectory.size() < 2 && summary->invalid_samples > 0) {
    throw Error(path + ": '" + summary->topic + "' has " + std::to_string(trajectory.size()) +
                " samples with a valid position: PX4 marked " +
                std::to_string(summary->invalid_samples) + " of its " + std::to_string(s->count()) +
                " estimates invalid (xy_valid false in " + std::to_string(horizontal_invalid) +
                ", z_valid false in " + std::to_string(vertical_invalid) +
                (horizontal_invalid > 0
                     ? "; without a horizontal fix from GPS, vision or optical flow its x and y "
                       "are frozen or drifting"
                     : "") +
                "). --keep-invalid reads the estimates as logged");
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
