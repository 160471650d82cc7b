#include "cdr.h"

#include <cmath>
#include <cstring>

#include "byte_reader.h"

namespace eva::internal {
namespace {

class CdrReader {
 public:
  CdrReader(std::string_view data, MessageEncoding encoding, const std::string& where)
      : r_(data, where), ros1_(encoding == MessageEncoding::kRos1) {
    if (ros1_) return;  // No header.
    if (data.size() < 4) r_.Fail("shorter than its CDR header");
    const uint8_t kind = r_.U8(), little = r_.U8();
    r_.Skip(2);  // Options.
    if (kind != 0 || (little != 1 && little != 3)) {
      r_.Fail("not little-endian plain CDR (encapsulation " + std::to_string(kind) + " " +
              std::to_string(little) + ")");
    }
  }
  template <typename T>
  T Read() {
    Align(sizeof(T));
    return r_.Read<T>();
  }
  double F64() { return Read<double>(); }
  uint32_t U32() { return Read<uint32_t>(); }
  std::string String() {
    const uint32_t n = U32();
    std::string s(r_.Bytes(n));
    if (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  // A std_msgs/Header's stamp (ROS1's Header starts with its seq; its
  // seconds are unsigned).
  double HeaderStamp() {
    if (ros1_) {
      Read<uint32_t>();  // seq.
      const uint32_t sec = Read<uint32_t>();
      return sec + 1e-9 * Read<uint32_t>();
    }
    const int32_t sec = Read<int32_t>();
    const uint32_t nanosec = Read<uint32_t>();
    return sec + 1e-9 * nanosec;
  }
  bool ros1() const { return ros1_; }
  Eigen::Vector3d Vector3() {
    const double x = F64(), y = F64(), z = F64();
    return {x, y, z};
  }
  Eigen::Quaterniond Quaternion() {
    const double x = F64(), y = F64(), z = F64(), w = F64();
    return Eigen::Quaterniond(w, x, y, z);
  }
  void Skip(size_t doubles) {
    for (size_t k = 0; k < doubles; ++k) F64();
  }
  size_t left() const { return r_.left(); }
  [[noreturn]] void Fail(const std::string& why) { r_.Fail(why); }
  uint32_t Count(size_t element_bytes) {
    const uint32_t n = U32();
    if (static_cast<uint64_t>(n) * element_bytes > r_.left()) {
      r_.Fail("shorter than its type: a sequence of " + std::to_string(n) +
              " elements longer than the rest of the message");
    }
    return n;
  }

 private:
  void Align(size_t n) {
    if (ros1_) return;  // ROS1's fields are packed.
    const size_t offset = (r_.position() - 4) % n;
    if (offset != 0) r_.Skip(n - offset);
  }
  ByteReader r_;
  bool ros1_;
};

class CdrWriter {
 public:
  CdrWriter() : data_{0, 1, 0, 0} {}
  template <typename T>
  void Write(T value) {
    while ((data_.size() - 4) % sizeof(T) != 0) data_.push_back('\0');
    const size_t at = data_.size();
    data_.resize(at + sizeof(T));
    std::memcpy(&data_[at], &value, sizeof(T));
  }
  void String(const std::string& s) {
    Write<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    data_ += s;
    data_.push_back('\0');
  }
  void Stamp(double t) {
    const double sec = std::floor(t);
    int64_t nanosec = std::llround((t - sec) * 1e9);
    int32_t s = static_cast<int32_t>(sec);
    if (nanosec >= 1000000000) {
      ++s;
      nanosec -= 1000000000;
    }
    Write<int32_t>(s);
    Write<uint32_t>(static_cast<uint32_t>(nanosec));
  }
  void Vector3(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) Write<double>(v[k]);
  }
  void Quaternion(const Eigen::Quaterniond& q) {
    Write<double>(q.x());
    Write<double>(q.y());
    Write<double>(q.z());
    Write<double>(q.w());
  }
  void Zeros(int doubles) {
    for (int k = 0; k < doubles; ++k) Write<double>(0.0);
  }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

void Pose(CdrWriter* w, const StampedPose& p) {
  w->Vector3(p.position_m);
  w->Quaternion(p.orientation);
}

}  // namespace

namespace {

// px4_msgs/msg/VehicleOdometry as PX4 v1.14 and later define it: timestamp,
// timestamp_sample (uint64, us), pose_frame (uint8), position[3], q[4]
// (float32, w first), velocity_frame (uint8), velocity[3],
// angular_velocity[3] and three variances[3] (float32), reset_counter
// (uint8), quality (int8). In PX4's frames; a velocity in the body frame is
// rotated into the local frame, and an unknown velocity frame is none.
PoseMessage DecodePx4Odometry(CdrReader* r) {
  constexpr uint8_t kBodyFrd = 3;
  PoseMessage m;
  const uint64_t timestamp_us = r->Read<uint64_t>();
  r->Read<uint64_t>();  // timestamp_sample.
  const uint8_t pose_frame = r->Read<uint8_t>();
  float p[3], q[4], v[3];
  for (float& x : p) x = r->Read<float>();
  for (float& x : q) x = r->Read<float>();
  const uint8_t velocity_frame = r->Read<uint8_t>();
  for (float& x : v) x = r->Read<float>();
  for (int k = 0; k < 12; ++k) r->Read<float>();  // Angular velocity, variances.
  m.reset_counter = r->Read<uint8_t>();
  r->Read<int8_t>();  // quality.
  // Up to the padding of an 8-byte alignment after the last field.
  if (r->left() >= 8) {
    r->Fail("longer than px4_msgs/msg/VehicleOdometry of PX4 v1.14 and later (" +
            std::to_string(r->left()) +
            " bytes more): the message of an older PX4, whose layout eva does not read");
  }
  if (pose_frame != 1 && pose_frame != 2) {
    r->Fail("pose_frame " + std::to_string(pose_frame) + " is neither NED (1) nor FRD (2)");
  }
  m.stamp_s = 1e-6 * static_cast<double>(timestamp_us);
  m.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  m.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  m.velocity_mps = Eigen::Vector3d(v[0], v[1], v[2]);
  m.has_velocity = velocity_frame >= 1 && velocity_frame <= kBodyFrd && m.velocity_mps.allFinite();
  m.velocity_in_world = true;
  if (!m.has_velocity) m.velocity_mps.setZero();
  if (m.has_velocity && velocity_frame == kBodyFrd) {
    m.velocity_mps = m.orientation.normalized() * m.velocity_mps;
  }
  return m;
}

}  // namespace

PoseMessage DecodeCdrPose(std::string_view data, const std::string& type, const std::string& where,
                          MessageEncoding encoding) {
  CdrReader r(data, encoding, where + " (" + type + ")");
  if (type == kPx4Odometry) {
    if (r.ros1()) r.Fail("px4_msgs are ROS 2 messages, not ros1-encoded ones");
    return DecodePx4Odometry(&r);
  }
  PoseMessage m;
  m.stamp_s = r.HeaderStamp();
  m.frame_id = r.String();
  if (type == "nav_msgs/Odometry" || type == "geometry_msgs/TransformStamped") {
    m.child_frame_id = r.String();
  }
  if (type == "geometry_msgs/TransformStamped") {
    m.position_m = r.Vector3();
    m.orientation = r.Quaternion();
    return m;
  }
  if (type == kPointStamped) {
    m.position_m = r.Vector3();
    return m;
  }
  m.position_m = r.Vector3();
  m.orientation = r.Quaternion();
  if (type == "geometry_msgs/PoseStamped") return m;
  r.Skip(36);  // The pose's covariance.
  if (type == "nav_msgs/Odometry") {
    m.velocity_mps = r.Vector3();
    m.has_velocity = true;
    r.Skip(3 + 36);  // Angular velocity, covariance.
  }
  return m;
}

StampedVelocity DecodeCdrTwist(std::string_view data, const std::string& where,
                               MessageEncoding encoding) {
  CdrReader r(data, encoding, where + " (" + std::string(kTwistStamped) + ")");
  StampedVelocity v;
  v.stamp_s = r.HeaderStamp();
  r.String();  // frame_id.
  v.velocity_mps = r.Vector3();
  r.Vector3();  // Angular.
  return v;
}

std::vector<FrameTransform> DecodeCdrTfMessage(std::string_view data, const std::string& where,
                                               MessageEncoding encoding) {
  CdrReader r(data, encoding, where + " (tf2_msgs/TFMessage)");
  // Each TransformStamped holds at least 8 + 4 + 4 + 56 bytes.
  const uint32_t n = r.Count(72);
  std::vector<FrameTransform> transforms(n);
  for (FrameTransform& t : transforms) {
    t.stamp_s = r.HeaderStamp();
    t.parent = TfFrameId(r.String());
    t.child = TfFrameId(r.String());
    t.translation = r.Vector3();
    t.rotation = r.Quaternion();
  }
  return transforms;
}

std::string EncodeCdrOdometry(const StampedPose& pose, const Eigen::Vector3d& body_velocity_mps,
                              const std::string& frame_id, const std::string& child_frame_id) {
  CdrWriter w;
  w.Stamp(pose.stamp_s);
  w.String(frame_id);
  w.String(child_frame_id);
  Pose(&w, pose);
  w.Zeros(36);
  w.Vector3(body_velocity_mps);
  w.Zeros(3 + 36);
  return w.data();
}

std::string EncodeCdrPath(double stamp_s, const std::vector<StampedPose>& poses,
                          const std::string& frame_id) {
  CdrWriter w;
  w.Stamp(stamp_s);
  w.String(frame_id);
  w.Write<uint32_t>(static_cast<uint32_t>(poses.size()));
  for (const StampedPose& p : poses) {
    w.Stamp(p.stamp_s);
    w.String(frame_id);
    Pose(&w, p);
  }
  return w.data();
}

}  // namespace eva::internal
