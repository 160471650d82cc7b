// Reading and writing flight logs.
//
// Formats (LogFormatNames(); `eva log formats` and the README's table list
// them with their extensions):
//   csv    eva's CSV: a header row names the columns; t (or t_s, time), x, y,
//          z are required; vx vy vz, ax ay az, qx qy qz qw and yaw are read
//          when present; other columns are ignored.
//   tum    TUM RGB-D: "t x y z qx qy qz qw" per row, '#' comments.
//   euroc  EuRoC MAV ground truth CSV: ns timestamp, p, q (w first), and
//          v when the row has it (the 17-column state estimate).
//   bag    ROS1 bag (Debian's rosbag_storage).
//   bag2   ROS 2 bag: a folder (metadata.yaml with its .db3 or .mcap files)
//          or a single sqlite3 .db3 file.
//   mcap   MCAP file of ROS 2 messages (CDR).
//   ulog   PX4 ULog (.ulg).
// Bags and MCAP: nav_msgs/Odometry (twist in the child frame, rotated into
// the world), geometry_msgs/PoseStamped (with a ROS1 TwistStamped topic of
// the same namespace for the velocity), PoseWithCovarianceStamped,
// TransformStamped, or TF with the topic "/tf:PARENT.CHILD"; the topic
// chosen by name (with or without its leading slash) or the only odometry,
// else pose, topic; samples in the order of the messages' header stamps (the
// log time where a message has none). ULog: the topic NAME[:INSTANCE] (default
// vehicle_local_position), in ENU unless frame is "ned" (ulog_format.cc);
// samples whose position is NaN (PX4's "not set") are dropped and counted,
// and so are those whose estimate PX4 marked invalid (xy_valid or z_valid
// false) unless keep_invalid_estimates; the estimator's position resets
// (xy_reset_counter, z_reset_counter; vehicle_odometry's reset_counter,
// also in px4_msgs VehicleOdometry of ROS 2 bags) are reported, the jumps
// left as logged.
// auto detects the format by extension (.csv: EuRoC when its header or
// first time stamp says so, else eva's CSV), else by the file's first bytes.
//
// Bad rows (wrong number of fields, non-numbers, NaN or infinity,
// timestamps that go backwards, undecodable messages) stop the read with an
// eva::Error that names the file and line (or message), or with
// skip_bad_rows are skipped and counted. So is a recording cut short (a
// ULog or MCAP file without its end, a ROS1 bag without a usable index):
// with skip_bad_rows what it holds before the cut is read (of a bag, its
// whole chunks, as `rosbag reindex` keeps them) and the cut is one bad row.
// TUM and eva CSV stamps are seconds, or nanoseconds since the Unix epoch
// when the first one is (ORB-SLAM3 writes such TUM files; the summary says
// so). A row with the same stamp as the previous one is dropped (the first
// stands) and counted in duplicate_stamps, as evo reads such files. Missing
// velocities and accelerations are derived by the smoothing differentiator
// when derive_missing is set (the summary says so).
#pragma once

#include <string>
#include <vector>

#include "eva/log/trajectory.h"
#include "eva/log/trajectory_differentiator.h"

namespace eva {

// The formats' names, in the table's order; with `writable`, only those eva
// writes.
std::vector<std::string> LogFormatNames(bool writable = false);
// One line per format: name, extensions, what it is.
std::string LogFormatHelp();
// The first extension of a format (".csv"); "" for an unknown name.
std::string LogFormatExtension(const std::string& name);

struct TrajectoryReadOptions {
  std::string format = "auto";  // A name of LogFormatNames(), or auto.
  // Formats with topics (bag, bag2, mcap, ulog; motive: a rigid body); empty: default.
  std::string topic;
  // PX4's logs (ulog, px4_msgs topics of bag2 and mcap): enu (converted from
  // PX4's NED) or ned; motive: enu (converted from Motive's Y up) or motive.
  std::string frame = "enu";
  bool skip_bad_rows = false;
  // PX4's logs: keep the samples whose position the estimator marked invalid
  // (xy_valid or z_valid false; before a fix, or with no horizontal aiding:
  // x, y frozen or drifting) instead of dropping them; and the logged
  // velocity where v_xy_valid or v_z_valid is false.
  bool keep_invalid_estimates = false;
  bool derive_missing = true;  // Velocity and acceleration by DifferentiateTrajectory.
  DifferentiatorOptions differentiator;
};

// A jump of the logged position made by the autopilot's estimator (PX4's
// EKF resets its horizontal or vertical position when it changes aiding
// source or rejects its state): at t_s the trajectory jumps by delta_m, in
// the frame read. delta_m is NaN where the log does not hold it.
struct EstimatorReset {
  double t_s = 0.0;
  std::string axes;  // "xy", "z", or "any" (vehicle_odometry's reset_counter; delta NaN).
  Eigen::Vector3d delta_m = Eigen::Vector3d::Zero();
};

struct TrajectoryReadSummary {
  std::string path;
  std::string format;            // The format actually read.
  std::string topic;             // Bags, MCAP, ULog: the topic read.
  std::string message_type;      // Its type.
  std::string velocity_topic;    // Bags, MCAP: the TwistStamped topic used, if any.
  std::string frame;             // PX4's logs: enu or ned; motive: enu or motive.
  int64_t rows = 0;              // Rows or messages accepted (TF: the chain's poses).
  int64_t bad_rows = 0;          // Skipped with skip_bad_rows.
  int64_t duplicate_stamps = 0;  // Rows dropped for repeating a stamp.
  // Samples without a position, dropped: PX4's NaN ("not set"), Motive's
  // frames where the rigid body was not tracked.
  int64_t unset_samples = 0;
  // PX4: samples whose position the estimator marked invalid, dropped (see
  // keep_invalid_estimates).
  int64_t invalid_samples = 0;
  std::vector<EstimatorReset> estimator_resets;  // PX4, in time order.
  // TUM, eva CSV: the stamps were nanoseconds since the Unix epoch (read as such).
  bool nanosecond_stamps = false;
  std::vector<std::string> bad_row_messages;  // The first 10, "file:line: why".
};

// Throws eva::Error for a missing, unreadable or malformed file, with the
// file and line; for a topic it does not have (listing those it has); for a
// --topic given to a format without topics, or a frame other than enu to a
// format that has none (all but PX4's logs and Motive's); and for a log with
// fewer than two samples.
Trajectory ReadTrajectory(const std::string& path, const TrajectoryReadOptions& options = {},
                          TrajectoryReadSummary* summary = nullptr);

// Writes atomically (atomic_file.h); "auto" picks the format by extension.
// Bags and MCAP hold nav_msgs/Odometry on `topic`.
void WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                     const std::string& format = "auto", bool overwrite = false,
                     const std::string& topic = "/eva/odometry");

// A planned path at a time: a local plan's positions and their times (s).
struct TimedPath {
  double t_s = 0.0;
  std::vector<Eigen::Vector3d> positions_m;
  std::vector<double> times_s;
};

// A flight as a ROS 2 MCAP file (Foxglove opens it): the trajectory as
// nav_msgs/msg/Odometry on /eva/odometry and every plan as
// nav_msgs/msg/Path on /eva/plan, in the frame "world". Atomic.
void WriteFlightMcap(const std::string& path, const Trajectory& flown,
                     const std::vector<TimedPath>& plans, bool overwrite);

}  // namespace eva
