// EuRoC MAV ground truth CSV: "#timestamp, p_RS_R_x [m], p_RS_R_y [m],
// p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []" (vicon0) and, in
// the state estimate files, v_RS_R_{x,y,z} [m s^-1] followed by gyro and
// accelerometer biases; or the position alone (leica0, the laser tracker of
// the Machine Hall sequences: "#timestamp [ns],p_RS_R_x [m],p_RS_R_y
// [m],p_RS_R_z [m]"). Time stamps are integer nanoseconds.
#include <cinttypes>
#include <cstdio>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"

namespace eva::internal {

Trajectory ReadEuroc(const std::string& path, RowValidator* validator) {
  Trajectory trajectory;
  size_t width = 0;
  ForEachTextRow(path, [&](int64_t line, const std::vector<std::string>& f) {
    if (width == 0) {
      if (f.size() != 4 && f.size() < 8) {
        validator->Reject(line,
                          "expected 4 fields (timestamp, p: leica0) or at least 8 (timestamp, p, "
                          "q), found " +
                              std::to_string(f.size()));
        return;
      }
      width = f.size();
      trajectory.has_orientation = width >= 8;
      trajectory.has_velocity = width >= 11;
      if (trajectory.has_velocity) trajectory.velocity_source = "logged";
    }
    if (f.size() != width) {
      validator->Reject(
          line, "expected " + std::to_string(width) + " fields, found " + std::to_string(f.size()));
      return;
    }
    int64_t ns = 0;
    if (!ParseInteger(f[0], &ns)) {
      validator->Reject(line, "the time stamp '" + f[0] + "' is not an integer (nanoseconds)");
      return;
    }
    double v[10] = {0, 0, 0, 1, 0, 0, 0};  // Without q: the identity.
    const size_t numbers = trajectory.has_velocity ? 10 : trajectory.has_orientation ? 7 : 3;
    if (!ParseRowNumbers(f, 1, numbers, line, validator, v)) return;
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (q.norm() < 1e-6) {
      validator->Reject(line, "the quaternion is zero");
      return;
    }
    const double t = static_cast<double>(ns) * 1e-9;
    if (!validator->AcceptStamp(line, static_cast<long double>(ns), t)) return;
    TrajectorySample s;
    s.t_s = t;
    s.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
    s.orientation = q.normalized();
    if (trajectory.has_velocity) s.velocity_mps = Eigen::Vector3d(v[7], v[8], v[9]);
    trajectory.samples.push_back(s);
  });
  return trajectory;
}

void WriteEuroc(const std::string& path, const Trajectory& trajectory) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw Error(path + ": cannot write");
  if (!trajectory.has_orientation && !trajectory.has_velocity) {
    // Positions alone: leica0's layout, rather than an attitude made up.
    std::fprintf(f, "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n");
    for (const TrajectorySample& s : trajectory.samples) {
      std::fprintf(f, "%" PRId64 ",%.9g,%.9g,%.9g\n",
                   static_cast<int64_t>(std::llround(s.t_s * 1e9)), s.position_m.x(),
                   s.position_m.y(), s.position_m.z());
    }
    if (std::fclose(f) != 0) throw Error(path + ": write error");
    return;
  }
  std::fprintf(
      f,
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
      "q_RS_y [], q_RS_z []%s\n",
      trajectory.has_velocity ? ", v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1]" : "");
  for (const TrajectorySample& s : trajectory.samples) {
    const Eigen::Quaterniond& q = s.orientation;
    const auto ns = static_cast<int64_t>(std::llround(s.t_s * 1e9));
    std::fprintf(f, "%" PRId64 ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", ns, s.position_m.x(),
                 s.position_m.y(), s.position_m.z(), q.w(), q.x(), q.y(), q.z());
    if (trajectory.has_velocity) {
      std::fprintf(f, ",%.9g,%.9g,%.9g", s.velocity_mps.x(), s.velocity_mps.y(),
                   s.velocity_mps.z());
    }
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) throw Error(path + ": write error");
}

}  // namespace eva::internal
