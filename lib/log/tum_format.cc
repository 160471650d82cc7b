// TUM RGB-D trajectory format: "timestamp tx ty tz qx qy qz qw" per line
// (seconds, metres, unit quaternion with w last), '#' comments.
#include <cstdio>
#include <fstream>

#include "eva/common/error.h"
#include "log_formats.h"

namespace eva::internal {

Trajectory ReadTum(const std::string& path, RowValidator* validator) {
  Trajectory trajectory;
  trajectory.has_orientation = true;
  ForEachTextRow(path, [&](int64_t line, const std::vector<std::string>& f) {
    if (f.size() != 8) {
      validator->Reject(
          line, "expected 8 fields (t x y z qx qy qz qw), found " + std::to_string(f.size()));
      return;
    }
    long double stamp = 0.0L;
    double v[8];
    if (!validator->ParseStamp(line, f[0], &stamp, &v[0])) return;
    if (!ParseRowNumbers(f, 1, 7, line, validator, v + 1)) return;
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-6) {
      validator->Reject(line, "the quaternion is zero");
      return;
    }
    if (!validator->AcceptStamp(line, stamp, v[0])) return;
    TrajectorySample s;
    s.t_s = v[0];
    s.position_m = Eigen::Vector3d(v[1], v[2], v[3]);
    s.orientation = q.normalized();
    trajectory.samples.push_back(s);
  });
  return trajectory;
}

void WriteTum(const std::string& path, const Trajectory& trajectory) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw Error(path + ": cannot write");
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (const TrajectorySample& s : trajectory.samples) {
    const Eigen::Quaterniond& q = s.orientation;
    std::fprintf(f, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", s.t_s, s.position_m.x(),
                 s.position_m.y(), s.position_m.z(), q.x(), q.y(), q.z(), q.w());
  }
  if (std::fclose(f) != 0) throw Error(path + ": write error");
}

}  // namespace eva::internal
