// eva's CSV: a header row of column names, then one row per sample. Written
// columns: t, x, y, z, then vx vy vz, ax ay az and qx qy qz qw when present.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log/log_formats.h"

namespace eva::internal {
namespace {

// Index of the first of `names` in the header, or -1.
int ColumnOf(const std::vector<std::string>& header, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it != header.end()) return static_cast<int>(it - header.begin());
  }
  return -1;
}

}  // namespace

Trajectory ReadEvaCsv(const std::string& path, RowValidator* validator) {
  Trajectory trajectory;
  std::vector<std::string> header;
  int t_col = -1, p_col[3], v_col[3], a_col[3], q_col[4], yaw_col = -1;
  ForEachTextRow(path, [&](int64_t line, const std::string&, const std::vector<std::string>& f) {
    if (header.empty()) {
      double probe;
      if (ParseFiniteNumber(f[0], &probe)) {
        throw Error(validator->Where(line) +
                    ": eva's CSV needs a header row naming the columns (t, x, y, z, ...); "
                    "for other layouts give --format tum or euroc");
      }
      header = f;
      t_col = ColumnOf(header, {"t", "t_s", "time"});
      const char* p_names[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) p_col[a] = ColumnOf(header, {p_names[a]});
      if (t_col < 0) throw Error(validator->Where(line) + ": the header has no column 't'");
      for (int a = 0; a < 3; ++a) {
        if (p_col[a] < 0) {
          throw Error(validator->Where(line) + ": the header has no column '" + p_names[a] + "'");
        }
      }
      const char* v_names[3] = {"vx", "vy", "vz"};
      const char* a_names[3] = {"ax", "ay", "az"};
      const char* q_names[4] = {"qx", "qy", "qz", "qw"};
      trajectory.has_velocity = trajectory.has_acceleration = trajectory.has_orientation = true;
      for (int a = 0; a < 3; ++a) {
        v_col[a] = ColumnOf(header, {v_names[a]});
        a_col[a] = ColumnOf(header, {a_names[a]});
        trajectory.has_velocity = trajectory.has_velocity && v_col[a] >= 0;
        trajectory.has_acceleration = trajectory.has_acceleration && a_col[a] >= 0;
      }
      for (int a = 0; a < 4; ++a) {
        q_col[a] = ColumnOf(header, {q_names[a]});
        trajectory.has_orientation = trajectory.has_orientation && q_col[a] >= 0;
      }
      yaw_col = ColumnOf(header, {"yaw"});
      if (!trajectory.has_orientation && yaw_col >= 0) trajectory.has_orientation = true;
      if (trajectory.has_velocity) trajectory.velocity_source = "logged";
      if (trajectory.has_acceleration) trajectory.acceleration_source = "logged";
      return;
    }
    if (f.size() != header.size()) {
      validator->Reject(line, "expected " + std::to_string(header.size()) +
                                  " fields as the header, found " + std::to_string(f.size()));
      return;
    }
    const auto number = [&](int col, double* out) {
      return ParseRowNumbers(f, static_cast<size_t>(col), 1, line, validator, out);
    };
    TrajectorySample s;
    long double stamp = 0.0L;
    if (!validator->ParseStamp(line, f[static_cast<size_t>(t_col)], &stamp, &s.t_s)) return;
    for (int a = 0; a < 3; ++a) {
      if (!number(p_col[a], &s.position_m[a])) return;
      if (trajectory.has_velocity && !number(v_col[a], &s.velocity_mps[a])) return;
      if (trajectory.has_acceleration && !number(a_col[a], &s.acceleration_mps2[a])) return;
    }
    if (q_col[0] >= 0 && q_col[1] >= 0 && q_col[2] >= 0 && q_col[3] >= 0) {
      double q[4];
      for (int a = 0; a < 4; ++a) {
        if (!number(q_col[a], &q[a])) return;
      }
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (quat.norm() < 1e-6) {
        validator->Reject(line, "the quaternion is zero");
        return;
      }
      s.orientation = quat.normalized();
    } else if (yaw_col >= 0) {
      double yaw;
      if (!number(yaw_col, &yaw)) return;
      s.orientation = OrientationFromYaw(yaw);
    }
    if (!validator->AcceptStamp(line, stamp, s.t_s)) return;
    trajectory.samples.push_back(s);
  });
  if (header.empty()) throw Error(validator->Where(1) + ": the file is empty");
  return trajectory;
}

void WriteEvaCsv(const std::string& path, const Trajectory& trajectory) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw Error(path + ": cannot write");
  std::fprintf(f, "t,x,y,z%s%s%s\n", trajectory.has_velocity ? ",vx,vy,vz" : "",
               trajectory.has_acceleration ? ",ax,ay,az" : "",
               trajectory.has_orientation ? ",qx,qy,qz,qw" : "");
  for (const TrajectorySample& s : trajectory.samples) {
    std::fprintf(f, "%.9f,%.9g,%.9g,%.9g", s.t_s, s.position_m.x(), s.position_m.y(),
                 s.position_m.z());
    if (trajectory.has_velocity) {
      std::fprintf(f, ",%.9g,%.9g,%.9g", s.velocity_mps.x(), s.velocity_mps.y(),
                   s.velocity_mps.z());
    }
    if (trajectory.has_acceleration) {
      std::fprintf(f, ",%.9g,%.9g,%.9g", s.acceleration_mps2.x(), s.acceleration_mps2.y(),
                   s.acceleration_mps2.z());
    }
    if (trajectory.has_orientation) {
      const Eigen::Quaterniond& q = s.orientation;
      std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g", q.x(), q.y(), q.z(), q.w());
    }
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) throw Error(path + ": write error");
}

}  // namespace eva::internal
