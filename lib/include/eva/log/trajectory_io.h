// Reading and writing flight logs.
//
// Formats:
//   csv    eva's CSV: a header row names the columns; t (or t_s, time), x, y,
//          z are required; vx vy vz, ax ay az, qx qy qz qw and yaw are read
//          when present; other columns are ignored.
//   tum    TUM RGB-D: "t x y z qx qy qz qw" per row, '#' comments.
//   euroc  EuRoC MAV ground truth CSV: ns timestamp, p, q (w first), and
//          v when the row has it (the 17-column state estimate).
//   bag    ROS1 bag: nav_msgs/Odometry (twist in the child frame, rotated
//          into the world by the pose's orientation, as ROS defines it) or
//          geometry_msgs/PoseStamped, with the velocity of a TwistStamped topic
//          in the same namespace (taken as world-frame) when there is one.
//          The topic is chosen by name or is the only odometry topic (else
//          the only PoseStamped topic).
//   auto   by extension (.bag, .tum, .txt = TUM, .csv: EuRoC when its header
//          or its first time stamp says so, else eva's CSV).
// Bad rows (wrong number of fields, non-numbers, NaN or infinity,
// timestamps that go backwards) stop the read with an eva::Error that names
// the file and line (or bag message), or with skip_bad_rows are skipped and
// counted. A row with the same stamp as the previous one is dropped (the
// first stands) and counted in duplicate_stamps, as evo reads such files. Missing velocities and
// accelerations are derived by the smoothing differentiator when derive_missing is set (the summary
// says so).
#pragma once

#include <string>
#include <vector>

#include "eva/log/trajectory.h"
#include "eva/log/trajectory_differentiator.h"

namespace eva {

enum class TrajectoryFormat { kAuto, kEvaCsv, kTum, kEuroc, kBag };

// "auto", "csv", "tum", "euroc" or "bag"; throws eva::Error otherwise.
TrajectoryFormat ParseTrajectoryFormat(const std::string& name);
std::string TrajectoryFormatName(TrajectoryFormat format);

struct TrajectoryReadOptions {
  TrajectoryFormat format = TrajectoryFormat::kAuto;
  std::string topic;  // Bags: the topic to read (empty: the only odometry topic).
  bool skip_bad_rows = false;
  bool derive_missing = true;  // Velocity and acceleration by DifferentiateTrajectory.
  DifferentiatorOptions differentiator;
};

struct TrajectoryReadSummary {
  std::string path;
  std::string format;                         // The format actually read.
  std::string topic;                          // Bags: the topic read.
  std::string message_type;                   // Bags: its type.
  std::string velocity_topic;                 // Bags: the TwistStamped topic used, if any.
  int64_t rows = 0;                           // Rows or messages accepted.
  int64_t bad_rows = 0;                       // Skipped with skip_bad_rows.
  int64_t duplicate_stamps = 0;               // Rows dropped for repeating a stamp.
  std::vector<std::string> bad_row_messages;  // The first 10, "file:line: why".
};

// Throws eva::Error for a missing, unreadable or malformed file, with the
// file and line; for a bag without the topic asked for (listing those it
// has); and for a log with fewer than two samples.
Trajectory ReadTrajectory(const std::string& path, const TrajectoryReadOptions& options = {},
                          TrajectoryReadSummary* summary = nullptr);

// Writes atomically (atomic_file.h); kAuto picks the format by extension.
// Bags hold nav_msgs/Odometry on `topic`.
void WriteTrajectory(const std::string& path, const Trajectory& trajectory, TrajectoryFormat format,
                     bool overwrite, const std::string& topic = "/eva/odometry");

}  // namespace eva
