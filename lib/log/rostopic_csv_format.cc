// The CSV ROS1's `rostopic echo -p` (and `rostopic echo -b BAG -p`) writes
// of a topic: a header "%time,field.header.seq,field.header.stamp,
// field.header.frame_id,..." naming every field by its path in the message,
// then one row per message, times as integer nanoseconds (%time: when it was
// received or recorded; field.header.stamp: its header's).
//
// The message type is told by its fields, as pose_messages.h reads it from a
// bag: field.pose.pose.* with field.twist.twist.* (nav_msgs/Odometry, the
// twist in the child frame, rotated into the world), field.pose.pose.*
// (PoseWithCovarianceStamped), field.pose.* (PoseStamped),
// field.transform.* (TransformStamped) or field.point.* (PointStamped). The
// stamp is the header's, else %time; rows are ordered by it.
#include <algorithm>
#include <cmath>
#include <map>

#include "csv_dialect.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"
#include "pose_messages.h"

namespace eva::internal {
namespace {

constexpr char kTime[] = "%time";

// A message type by the fields it has: the prefixes of its position and
// orientation (none for a point), and of its linear velocity (none but for
// odometry).
struct FieldLayout {
  const char* type;
  const char* position;
  const char* orientation;
  const char* velocity;
  const char* required;  // A field only this type has, to tell it.
};

constexpr FieldLayout kLayouts[] = {
    {"nav_msgs/Odometry", "field.pose.pose.position.", "field.pose.pose.orientation.",
     "field.twist.twist.linear.", "field.twist.twist.linear.x"},
    {"geometry_msgs/PoseWithCovarianceStamped", "field.pose.pose.position.",
     "field.pose.pose.orientation.", nullptr, "field.pose.pose.position.x"},
    {"geometry_msgs/PoseStamped", "field.pose.position.", "field.pose.orientation.", nullptr,
     "field.pose.position.x"},
    {"geometry_msgs/TransformStamped", "field.transform.translation.", "field.transform.rotation.",
     nullptr, "field.transform.translation.x"},
    {"geometry_msgs/PointStamped", "field.point.", nullptr, nullptr, "field.point.x"},
};

}  // namespace

bool IsRostopicCsv(const std::string& path) {
  return FirstLineStartsWith(path, std::string(kTime) + ",");
}

Trajectory ReadRostopicCsv(const std::string& path, RowValidator* validator) {
  std::map<std::string, size_t> column;  // The first of a name, if it repeats.
  size_t width = 0;                      // The header's fields.
  const FieldLayout* layout = nullptr;
  int stamp_column = -1;
  int columns[10];  // x y z, qx qy qz qw, vx vy vz (-1: absent).
  std::vector<LoggedPose> poses;
  ForEachTextLine(path, [&](int64_t number, std::string* line) {
    if (number == 1) {
      StripByteOrderMark(line);
      const std::vector<std::string> names = SplitCommaFields(*line);
      width = names.size();
      for (size_t i = 0; i < names.size(); ++i) column.emplace(names[i], i);
      for (const FieldLayout& l : kLayouts) {
        if (column.count(l.required) != 0) {
          layout = &l;
          break;
        }
      }
      if (layout == nullptr) {
        throw Error(path +
                    ":1: a rostopic CSV of none of the types eva reads (nav_msgs/Odometry, "
                    "geometry_msgs/PoseStamped, PoseWithCovarianceStamped, "
                    "TransformStamped, PointStamped): no field.pose.position.x, "
                    "field.pose.pose.position.x, field.transform.translation.x or "
                    "field.point.x column");
      }
      const auto find = [&](const char* prefix, const char* axis) {
        if (prefix == nullptr) return -1;
        const auto it = column.find(std::string(prefix) + axis);
        if (it == column.end()) {
          throw Error(path + ":1: a " + std::string(layout->type) + " without its column '" +
                      prefix + axis + "'");
        }
        return static_cast<int>(it->second);
      };
      for (int k = 0; k < 3; ++k) columns[k] = find(layout->position, &"x\0y\0z"[2 * k]);
      for (int k = 0; k < 4; ++k) columns[3 + k] = find(layout->orientation, &"x\0y\0z\0w"[2 * k]);
      for (int k = 0; k < 3; ++k) columns[7 + k] = find(layout->velocity, &"x\0y\0z"[2 * k]);
      const auto stamp = column.find("field.header.stamp");
      if (stamp != column.end()) stamp_column = static_cast<int>(stamp->second);
      if (column.count(kTime) == 0) throw Error(path + ":1: no %time column");
      return true;
    }
    if (line->empty() || *line == "\r") return true;
    const std::vector<std::string> f = SplitCommaFields(*line);
    if (f.size() != width) {
      validator->Reject(number, "expected " + std::to_string(width) +
                                    " fields, as the header, found " + std::to_string(f.size()));
      return true;
    }
    int64_t received_ns = 0, stamp_ns = 0;
    if (!ParseInteger(f[column.at(kTime)], &received_ns) ||
        (stamp_column >= 0 && !ParseInteger(f[stamp_column], &stamp_ns))) {
      validator->Reject(number, "a time that is not an integer (nanoseconds)");
      return true;
    }
    double v[10] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
    for (int k = 0; k < 10; ++k) {
      if (columns[k] < 0) continue;
      if (!ParseFiniteNumber(f[columns[k]], &v[k])) {
        validator->Reject(number, "'" + f[columns[k]] + "' is not a finite number");
        return true;
      }
    }
    LoggedPose p;
    p.pose.stamp_s = 1e-9 * static_cast<double>(stamp_ns);
    p.pose.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
    p.pose.orientation = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);
    p.pose.velocity_mps = Eigen::Vector3d(v[7], v[8], v[9]);
    p.pose.has_velocity = layout->velocity != nullptr;
    p.log_time_s = 1e-9 * static_cast<double>(received_ns);
    p.index = number;
    poses.push_back(std::move(p));
    return true;
  });
  if (layout == nullptr) throw Error(path + ": an empty rostopic CSV");
  return PoseTrajectory(std::move(poses), layout->type, validator);
}

}  // namespace eva::internal
