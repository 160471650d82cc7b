// eva's CSV: a header row of column names, then one row per sample, in the
// dialect the header shows (csv_dialect.h). Names match in any case, and may
// carry their unit ("t [ms]", "x (mm)"), converted to eva's. Written
// columns: t, x, y, z, then vx vy vz, ax ay az and qx qy qz qw when present.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csv_dialect.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"

namespace eva::internal {
namespace {

// What a column holds, for the unit its header may give.
enum class Quantity { kTime, kLength, kVelocity, kAcceleration, kAngle, kQuaternion };

struct UnitFactor {
  const char* unit;
  double factor;  // To eva's unit.
};

// What a quantity is called in messages, and the units eva reads it in.
struct QuantityUnits {
  const char* what;
  std::vector<UnitFactor> units;
};

// The factor from a column's unit to eva's (s, m, m/s, m/s^2, rad); for
// time, 0 for seconds (ParseStamp's own reading, nanoseconds since the epoch
// included). Throws eva::Error naming the column for a unit eva does not
// read.
double FactorOf(Quantity quantity, const CsvColumn& column, const std::string& where) {
  static const QuantityUnits kQuantities[] = {
      // In the order of Quantity.
      {"a time",
       {{"", 0.0}, {"s", 0.0}, {"ms", 1e-3}, {"us", 1e-6}, {"\u00b5s", 1e-6}, {"ns", 1e-9}}},
      {"a position", {{"", 1.0}, {"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}}},
      {"a velocity", {{"", 1.0}, {"m/s", 1.0}}},
      {"an acceleration", {{"", 1.0}, {"m/s^2", 1.0}, {"m/s2", 1.0}, {"m/s\u00b2", 1.0}}},
      {"an angle", {{"", 1.0}, {"rad", 1.0}, {"deg", M_PI / 180.0}}},
      {"a quaternion component (no unit)", {{"", 1.0}}}};
  const QuantityUnits& q = kQuantities[static_cast<int>(quantity)];
  std::string units;
  for (const UnitFactor& u : q.units) {
    if (column.unit == u.unit) return u.factor;
    if (*u.unit != '\0') units += std::string(units.empty() ? "" : ", ") + u.unit;
  }
  throw Error(where + ": column '" + column.name + " [" + column.unit + "]': eva reads " + q.what +
              (units.empty() ? "" : " in " + units) + ", not in '" + column.unit + "'");
}

// The header's columns: index, name and factor of each column eva reads.
struct Columns {
  const std::vector<CsvColumn>* header = nullptr;
  std::string where;
  // Index of the column named `name` (in any case), or -1.
  int Index(const std::string& name) const {
    for (size_t i = 0; i < header->size(); ++i) {
      if (LowerCase((*header)[i].name) == name) return static_cast<int>(i);
    }
    return -1;
  }
  // Index of the first of `names` in the header, or -1; *factor its unit's.
  int Find(std::initializer_list<const char*> names, Quantity quantity, double* factor) const {
    for (const char* name : names) {
      const int i = Index(name);
      if (i < 0) continue;
      *factor = FactorOf(quantity, (*header)[static_cast<size_t>(i)], where);
      return i;
    }
    return -1;
  }
};

}  // namespace

Trajectory ReadEvaCsv(const std::string& path, RowValidator* validator) {
  Trajectory trajectory;
  CsvDialect dialect;
  std::vector<CsvColumn> header;
  int t_col = -1, p_col[3], v_col[3], a_col[3], q_col[4], yaw_col = -1;
  double t_unit = 0.0, p_factor[3], v_factor[3], a_factor[3], q_factor[4], yaw_factor = 1.0;
  // Each line split once, in the dialect its header shows.
  ForEachTextLine(path, [&](int64_t line, std::string* text) {
    if (line == 1) StripByteOrderMark(text);
    if (header.empty()) {
      dialect = CsvDialect::OfHeader(*text);
      const std::vector<std::string> names = dialect.Split(*text);
      if (names.empty()) return true;  // Blank, or a comment.
      double probe;
      if (ParseFiniteNumber(names[0], &probe)) {
        throw Error(validator->Where(line) +
                    ": eva's CSV needs a header row naming the columns (t, x, y, z, ...); "
                    "for other layouts give --format tum or euroc");
      }
      for (const std::string& name : names) header.push_back(ParseCsvColumn(name));
      const Columns columns{&header, validator->Where(line)};
      t_col = columns.Find({"t", "t_s", "time"}, Quantity::kTime, &t_unit);
      if (t_col < 0) {
        throw Error(validator->Where(line) + ": the header has no column 't'" +
                    (columns.Index("timestamp") >= 0
                         ? " (name the 'timestamp' column 't [us]', 't [ns]', ... with its "
                           "unit: PX4's CSVs count microseconds)"
                         : ""));
      }
      const char* p_names[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        p_col[a] = columns.Find({p_names[a]}, Quantity::kLength, &p_factor[a]);
        if (p_col[a] < 0) {
          throw Error(validator->Where(line) + ": the header has no column '" + p_names[a] + "'");
        }
      }
      const char* v_names[3] = {"vx", "vy", "vz"};
      const char* a_names[3] = {"ax", "ay", "az"};
      const char* q_names[4] = {"qx", "qy", "qz", "qw"};
      trajectory.has_velocity = trajectory.has_acceleration = trajectory.has_orientation = true;
      for (int a = 0; a < 3; ++a) {
        v_col[a] = columns.Find({v_names[a]}, Quantity::kVelocity, &v_factor[a]);
        a_col[a] = columns.Find({a_names[a]}, Quantity::kAcceleration, &a_factor[a]);
        trajectory.has_velocity = trajectory.has_velocity && v_col[a] >= 0;
        trajectory.has_acceleration = trajectory.has_acceleration && a_col[a] >= 0;
      }
      for (int a = 0; a < 4; ++a) {
        q_col[a] = columns.Find({q_names[a]}, Quantity::kQuaternion, &q_factor[a]);
        trajectory.has_orientation = trajectory.has_orientation && q_col[a] >= 0;
      }
      yaw_col = columns.Find({"yaw"}, Quantity::kAngle, &yaw_factor);
      if (!trajectory.has_orientation && yaw_col >= 0) trajectory.has_orientation = true;
      if (trajectory.has_velocity) trajectory.velocity_source = "logged";
      if (trajectory.has_acceleration) trajectory.acceleration_source = "logged";
      return true;
    }
    const std::vector<std::string> f = dialect.Split(*text);
    if (f.empty()) return true;
    if (f.size() != header.size()) {
      validator->Reject(line, "expected " + std::to_string(header.size()) +
                                  " fields as the header, found " + std::to_string(f.size()));
      return true;
    }
    // The number of column col in eva's unit.
    const auto number = [&](int col, double factor, double* out) {
      if (!ParseRowNumbers(f, static_cast<size_t>(col), 1, line, validator, out)) return false;
      *out *= factor;
      return true;
    };
    TrajectorySample s;
    long double stamp = 0.0L;
    if (!validator->ParseStamp(line, f[static_cast<size_t>(t_col)], &stamp, &s.t_s, t_unit)) {
      return true;
    }
    for (int a = 0; a < 3; ++a) {
      if (!number(p_col[a], p_factor[a], &s.position_m[a])) return true;
      if (trajectory.has_velocity && !number(v_col[a], v_factor[a], &s.velocity_mps[a]))
        return true;
      if (trajectory.has_acceleration && !number(a_col[a], a_factor[a], &s.acceleration_mps2[a])) {
        return true;
      }
    }
    if (q_col[0] >= 0 && q_col[1] >= 0 && q_col[2] >= 0 && q_col[3] >= 0) {
      double q[4];
      for (int a = 0; a < 4; ++a) {
        if (!number(q_col[a], q_factor[a], &q[a])) return true;
      }
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (quat.norm() < 1e-6) {
        validator->Reject(line, "the quaternion is zero");
        return true;
      }
      s.orientation = quat.normalized();
    } else if (yaw_col >= 0) {
      double yaw;
      if (!number(yaw_col, yaw_factor, &yaw)) return true;
      s.orientation = OrientationFromYaw(yaw);
    }
    if (!validator->AcceptStamp(line, stamp, s.t_s)) return true;
    trajectory.samples.push_back(s);
    return true;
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
