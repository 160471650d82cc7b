// OptiTrack Motive's CSV export (docs.optitrack.com, "Data Export: CSV";
// format versions 1.2x): a first line of "key,value" pairs (Format Version,
// Take Name, Capture Frame Rate, Rotation Type, Length Units, ...), a blank
// line, then header rows naming each column's asset type ("Rigid Body",
// "Marker", ...), asset name, ID, quantity ("Rotation", "Position", "Mean
// Marker Error") and axis, ending with the row "Frame,Time (Seconds),X,Y,...",
// then one row per frame. A frame where an asset was not tracked has its
// cells empty.
//
// The trajectory is one rigid body's (its name is the topic; a file with one
// rigid body needs none): its position (converted from the file's Length
// Units) and quaternion rotation (Rotation Type Quaternion; Euler angles are
// refused, since their convention is the export's). The frames where it was
// not tracked are left out and counted as unset samples.
//
// Axes: Motive's are Y up (the ground plane x-z), and the export keeps them
// unless a custom axis convention was chosen; the file does not say which.
// With frame "enu" (default) the Y-up axes are turned into eva's Z-up ones
// by the rotation of +90 degrees about x: (x, y, z) -> (x, -z, y), and the
// rotation alike (q = w + (x, y, z) -> w + (x, -z, y)). With frame "motive"
// the file's axes are kept (an export whose axes are already Z up).
#include <cmath>
#include <map>

#include "csv_dialect.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "log_formats.h"

namespace eva::internal {
namespace {

constexpr char kFirstKey[] = "Format Version";

// A rigid body's columns: qx qy qz qw, then x y z (-1: absent).
struct BodyColumns {
  int rotation[4] = {-1, -1, -1, -1};
  int position[3] = {-1, -1, -1};
  bool Complete() const {
    for (int c : rotation) {
      if (c < 0) return false;
    }
    for (int c : position) {
      if (c < 0) return false;
    }
    return true;
  }
};

// What the header of a Motive export says.
struct MotiveHeader {
  std::map<std::string, std::string> settings;  // The first line's pairs.
  std::map<std::string, BodyColumns> bodies;    // By name, in order of name.
  std::vector<std::string> other_assets;        // Markers, skeletons: not read.
  double metres_per_unit = 1.0;
  int64_t first_row = 0;  // The line of the first frame.
};

const std::string& FieldOr(const std::vector<std::string>& f, size_t i, const std::string& none) {
  return i < f.size() ? f[i] : none;
}

MotiveHeader ReadHeader(const std::string& path) {
  MotiveHeader h;
  std::vector<std::string> types, names, quantities, axes;
  bool done = false;
  ForEachTextLine(path, [&](int64_t number, std::string* line) {
    if (number == 1) StripByteOrderMark(line);
    const std::vector<std::string> f = SplitCommaFields(*line);
    const std::string where = path + ":" + std::to_string(number);
    if (number == 1) {
      if (f.empty() || f[0] != kFirstKey) {
        throw Error(where + ": not a Motive CSV export (its first field is not '" +
                    std::string(kFirstKey) + "')");
      }
      for (size_t i = 0; i + 1 < f.size(); i += 2) h.settings[f[i]] = f[i + 1];
      return true;
    }
    if (f.size() >= 2 && f[0].empty() && f[1] == "Type") types = f;
    if (f.size() >= 2 && f[0].empty() && f[1] == "Name") names = f;
    if (f.size() >= 2 && f[0].empty() && f[1].empty()) quantities = f;
    if (!f.empty() && f[0] == "Frame") {
      axes = f;
      h.first_row = number + 1;
      done = true;
      return false;
    }
    if (number > 12) throw Error(where + ": no 'Frame,Time (Seconds),...' header row by here");
    return true;
  });
  if (!done) throw Error(path + ": a Motive export without its 'Frame,Time' header row");
  if (types.empty() || names.empty() || quantities.empty()) {
    throw Error(path + ": a Motive export without its Type, Name and quantity header rows");
  }
  if (FieldOr(axes, 1, "").rfind("Time", 0) != 0) {
    throw Error(path + ":" + std::to_string(h.first_row - 1) +
                ": the second column is not 'Time (Seconds)'");
  }
  const auto setting = [&](const std::string& key) {
    const auto it = h.settings.find(key);
    return it == h.settings.end() ? std::string() : it->second;
  };
  const std::string rotation = setting("Rotation Type");
  if (rotation != "Quaternion") {
    throw Error(path + ":1: Rotation Type '" + rotation +
                "': eva reads quaternions (export with Rotation Type Quaternion: the order of "
                "Euler angles is the export's choice)");
  }
  const std::string units = LowerCase(setting("Length Units"));
  if (units == "meters" || units.empty()) {
    h.metres_per_unit = 1.0;
  } else if (units == "centimeters") {
    h.metres_per_unit = 1e-2;
  } else if (units == "millimeters") {
    h.metres_per_unit = 1e-3;
  } else {
    throw Error(path + ":1: Length Units '" + setting("Length Units") +
                "' (Meters, Centimeters or Millimeters)");
  }
  const std::string none;
  for (size_t c = 2; c < axes.size(); ++c) {
    const std::string& type = FieldOr(types, c, none);
    const std::string& name = FieldOr(names, c, none);
    if (type != "Rigid Body") {
      if (!type.empty() && (h.other_assets.empty() || h.other_assets.back() != name)) {
        h.other_assets.push_back(name);
      }
      continue;
    }
    BodyColumns& body = h.bodies[name];
    const std::string& quantity = FieldOr(quantities, c, none);
    const std::string& axis = axes[c];
    const std::string kAxes = "XYZW";
    const size_t a = axis.size() == 1 ? kAxes.find(axis[0]) : std::string::npos;
    if (quantity == "Rotation" && a != std::string::npos) body.rotation[a] = static_cast<int>(c);
    if (quantity == "Position" && a < 3) body.position[a] = static_cast<int>(c);
  }
  for (const auto& [name, body] : h.bodies) {
    if (!body.Complete()) {
      throw Error(path + ": rigid body '" + name +
                  "' lacks some of its Rotation X Y Z W and Position X Y Z columns");
    }
  }
  return h;
}

std::string BodyNames(const MotiveHeader& h) {
  std::string names;
  for (const auto& [name, body] : h.bodies) names += (names.empty() ? "" : ", ") + name;
  return names;
}

// The rigid body `topic` names (the only one when empty): its name and
// columns.
const std::pair<const std::string, BodyColumns>& FindBody(const std::string& path,
                                                          const MotiveHeader& h,
                                                          const std::string& topic) {
  if (h.bodies.empty()) {
    throw Error(path + ": no rigid body in this Motive export (export Rigid Bodies" +
                (h.other_assets.empty() ? std::string() : "; it holds markers or skeletons only") +
                ")");
  }
  if (topic.empty()) {
    if (h.bodies.size() == 1) return *h.bodies.begin();
    throw Error(path + ": " + std::to_string(h.bodies.size()) + " rigid bodies (" + BodyNames(h) +
                "): name one with --topic");
  }
  const auto it = h.bodies.find(topic);
  if (it == h.bodies.end()) {
    throw Error(path + ": no rigid body '" + topic + "' (rigid bodies: " + BodyNames(h) + ")");
  }
  return *it;
}

// Calls `frame(line, t_s field, body's 7 fields or null when untracked)`
// for every frame row.
template <typename Visit>
void ForEachFrame(const std::string& path, const MotiveHeader& h, const BodyColumns& body,
                  RowValidator* validator, Visit frame) {
  const std::string none;
  ForEachTextLine(path, [&](int64_t number, std::string* line) {
    if (number < h.first_row || line->empty() || *line == "\r") return true;
    const std::vector<std::string> f = SplitCommaFields(*line);
    std::string cells[7];
    int empty = 0;
    for (int k = 0; k < 7; ++k) {
      cells[k] =
          FieldOr(f, static_cast<size_t>(k < 4 ? body.rotation[k] : body.position[k - 4]), none);
      empty += cells[k].empty();
    }
    if (empty == 7) {
      frame(number, FieldOr(f, 1, none), nullptr);
    } else if (empty > 0) {
      validator->Reject(number, "the rigid body's rotation and position are partly empty");
    } else {
      frame(number, FieldOr(f, 1, none), cells);
    }
    return true;
  });
}

}  // namespace

bool IsMotiveCsv(const std::string& path) {
  return FirstLineStartsWith(path, std::string(kFirstKey) + ",");
}

Trajectory ReadMotive(const std::string& path, const TrajectoryReadOptions& options,
                      RowValidator* validator, TrajectoryReadSummary* summary) {
  if (options.frame != "enu" && options.frame != "motive") {
    throw Error(path + ": --frame '" + options.frame +
                "' is neither enu (Motive's Y-up axes turned Z up) nor motive (as exported)");
  }
  const MotiveHeader h = ReadHeader(path);
  const auto& [name, body] = FindBody(path, h, options.topic);
  summary->topic = name;
  summary->message_type = "Rigid Body";
  summary->frame = options.frame;
  const bool enu = options.frame == "enu";
  Trajectory trajectory;
  trajectory.has_orientation = true;
  ForEachFrame(path, h, body, validator,
               [&](int64_t line, const std::string& time, const std::string* cells) {
                 if (cells == nullptr) {
                   ++summary->unset_samples;
                   return;
                 }
                 long double stamp = 0.0L;
                 TrajectorySample s;
                 if (!validator->ParseStamp(line, time, &stamp, &s.t_s)) return;
                 double v[7];
                 for (int k = 0; k < 7; ++k) {
                   if (!ParseFiniteNumber(cells[k], &v[k])) {
                     validator->Reject(line, "'" + cells[k] + "' is not a finite number");
                     return;
                   }
                 }
                 Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
                 if (q.norm() < 1e-6) {
                   validator->Reject(line, "the quaternion is zero");
                   return;
                 }
                 Eigen::Vector3d p(v[4], v[5], v[6]);
                 p *= h.metres_per_unit;
                 if (enu) {
                   p = Eigen::Vector3d(p.x(), -p.z(), p.y());
                   q = Eigen::Quaterniond(q.w(), q.x(), -q.z(), q.y());
                 }
                 if (!validator->AcceptStamp(line, stamp, s.t_s)) return;
                 s.position_m = p;
                 s.orientation = q.normalized();
                 trajectory.samples.push_back(s);
               });
  return trajectory;
}

LogInfo MotiveInfo(const std::string& path) {
  const MotiveHeader h = ReadHeader(path);
  LogInfo info;
  info.path = path;
  info.format = "motive";
  for (const char* key :
       {"Format Version", "Take Name", "Capture Start Time", "Capture Frame Rate",
        "Export Frame Rate", "Rotation Type", "Length Units", "Coordinate Space"}) {
    const auto it = h.settings.find(key);
    if (it != h.settings.end() && !it->second.empty()) info.info.emplace_back(key, it->second);
  }
  if (!h.other_assets.empty()) {
    std::string names;
    for (const std::string& n : h.other_assets) names += (names.empty() ? "" : ", ") + n;
    info.info.emplace_back("not read (markers, skeletons)", names);
  }
  TrajectoryReadSummary ignored;
  RowValidator lenient(path, "line", /*skip_bad_rows=*/true, &ignored);
  bool first = true;
  for (const auto& [name, body] : h.bodies) {
    LogTopicInfo t;
    t.name = name;
    t.type = "Rigid Body";
    ForEachFrame(path, h, body, &lenient,
                 [&](int64_t, const std::string& time, const std::string* cells) {
                   double t_s = 0.0;
                   if (cells == nullptr || !ParseFiniteNumber(time, &t_s)) return;
                   if (t.count == 0 || t_s < t.first_s) t.first_s = t_s;
                   if (t.count == 0 || t_s > t.last_s) t.last_s = t_s;
                   ++t.count;
                 });
    if (t.count > 0) {
      info.start_s = first ? t.first_s : std::min(info.start_s, t.first_s);
      info.end_s = first ? t.last_s : std::max(info.end_s, t.last_s);
      first = false;
    }
    info.topics.push_back(t);
  }
  return info;
}

}  // namespace eva::internal
