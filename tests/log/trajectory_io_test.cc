// Flight logs: round trips through every format, the real files shipped in
// datasets/logs (EuRoC ground truth, a RotorS bag), a bag written by Debian's
// python3 rosbag module, and the bad-row policy.
#include "eva/log/trajectory_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "helix.h"
#include "test_util.h"

namespace eva {
namespace {

using test::Helix;
using test::ScratchDir;
using test::SourcePath;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void ExpectSame(const Trajectory& a, const Trajectory& b, bool velocity, bool acceleration,
                double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.samples[i].t_s, b.samples[i].t_s, 1e-8);
    EXPECT_LT((a.samples[i].position_m - b.samples[i].position_m).norm(), tol);
    EXPECT_LT(a.samples[i].orientation.angularDistance(b.samples[i].orientation), 1e-6);
    if (velocity) {
      EXPECT_LT((a.samples[i].velocity_mps - b.samples[i].velocity_mps).norm(), tol);
    }
    if (acceleration) {
      EXPECT_LT((a.samples[i].acceleration_mps2 - b.samples[i].acceleration_mps2).norm(), tol);
    }
  }
}

TEST(TrajectoryIo, RoundTripsEveryFormat) {
  const std::string dir = ScratchDir("trajectory_round_trip");
  const Trajectory helix = Helix(200);
  struct Case {
    std::string file;
    std::string format;
    bool velocity, acceleration;
  };
  for (const Case& c : {Case{"a.csv", "csv", true, true}, Case{"a.tum", "tum", false, false},
                        Case{"a_euroc.csv", "euroc", true, false},
                        Case{"a.bag", "bag", true, false}, Case{"a.mcap", "mcap", true, false}}) {
    SCOPED_TRACE(c.file);
    const std::string path = dir + "/" + c.file;
    WriteTrajectory(path, helix, c.format, false);
    TrajectoryReadSummary summary;
    TrajectoryReadOptions options;  // Format detected from the file.
    const Trajectory back = ReadTrajectory(path, options, &summary);
    EXPECT_EQ(summary.format, c.format);
    EXPECT_EQ(summary.rows, 200);
    ExpectSame(helix, back, c.velocity, c.acceleration, 1e-6);
    EXPECT_EQ(back.velocity_source, c.velocity ? "logged" : "derived");
    // Writing again without overwrite refuses and keeps the file.
    EXPECT_THROW(WriteTrajectory(path, helix, c.format, false), Error);
  }
}

// Text logs as spreadsheets and Windows write them: a UTF-8 byte order mark
// before the header, CRLF line ends. Each reads as the plain file does (the
// format detected from the header too).
TEST(TrajectoryIo, TextLogsWithAByteOrderMarkAndCrlfReadAsPlainOnes) {
  const std::string dir = ScratchDir("trajectory_bom");
  const Trajectory helix = Helix(50);
  for (const auto& [file, format] : std::vector<std::pair<std::string, std::string>>{
           {"a.csv", "csv"}, {"a.tum", "tum"}, {"a_euroc.csv", "euroc"}}) {
    SCOPED_TRACE(file);
    const std::string plain = dir + "/" + file;
    WriteTrajectory(plain, helix, format, false);
    std::string text = test::Slurp(plain);
    for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 2)) {
      text.insert(at, "\r");
    }
    const std::string windows = dir + "/windows_" + file;
    WriteText(windows, "\xEF\xBB\xBF" + text);
    TrajectoryReadSummary summary;
    const Trajectory read = ReadTrajectory(windows, {}, &summary);
    EXPECT_EQ(summary.format, format);
    ExpectSame(read, ReadTrajectory(plain), true, true, 1e-12);
  }
}

// The dialects users export CSV logs in, written by pandas: each reads as
// eva's own CSV, bit for bit (the units' to rounding: pandas multiplied
// them, eva divides).
TEST(TrajectoryIo, CsvDialectsOfSpreadsheetsRAndPandasReadAsEvasCsv) {
  const std::string dir = ScratchDir("trajectory_csv_dialects");
  const std::string flight = SourcePath("datasets/flights/forest-0.16-seed1/flight.csv");
  const Trajectory plain = ReadTrajectory(flight);
  ASSERT_GT(plain.size(), 1000u);
  for (const std::string dialect : {"semicolon", "semicolon_quoted", "quoted", "tabs", "units"}) {
    SCOPED_TRACE(dialect);
    const std::string path = dir + "/" + dialect + ".csv";
    ASSERT_EQ(test::RunPython("export_csv.py", "'" + flight + "' '" + path + "' " + dialect), 0);
    TrajectoryReadSummary summary;
    const Trajectory read = ReadTrajectory(path, {}, &summary);
    EXPECT_EQ(summary.format, "csv");
    EXPECT_EQ(read.velocity_source, "logged");
    EXPECT_EQ(read.acceleration_source, "logged");
    ASSERT_EQ(read.size(), plain.size());
    if (dialect == "units") {
      ExpectSame(read, plain, true, true, 1e-12);
      continue;
    }
    for (size_t i = 0; i < read.size(); ++i) {
      ASSERT_EQ(read.samples[i].t_s, plain.samples[i].t_s) << i;
      ASSERT_EQ(read.samples[i].position_m, plain.samples[i].position_m) << i;
      ASSERT_EQ(read.samples[i].velocity_mps, plain.samples[i].velocity_mps) << i;
      ASSERT_EQ(read.samples[i].orientation.coeffs(), plain.samples[i].orientation.coeffs()) << i;
    }
  }
  // Units eva converts, and ones it refuses, naming the column.
  WriteText(dir + "/ns.csv", "t (ns),X,Y,Z,yaw [deg]\n1000000000,0,0,0,90\n1500000000,1,0,0,90\n");
  TrajectoryReadOptions as_logged;
  as_logged.derive_missing = false;
  const Trajectory ns = ReadTrajectory(dir + "/ns.csv", as_logged);
  ASSERT_EQ(ns.size(), 2u);
  EXPECT_EQ(ns.samples[1].t_s, 1.5);
  EXPECT_NEAR(ns.samples[1].orientation.angularDistance(OrientationFromYaw(M_PI / 2)), 0.0, 1e-12);
  WriteText(dir + "/feet.csv", "t,x [ft],y,z\n0,0,0,0\n");
  try {
    ReadTrajectory(dir + "/feet.csv");
    FAIL() << "feet read";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), (dir + "/feet.csv:1: column 'x [ft]': eva reads a position in m, cm, "
                                  "mm, not in 'ft'")
                               .c_str());
  }
  // PX4's CSVs (pyulog's ulog2csv) name their microseconds 'timestamp'.
  WriteText(dir + "/px4.csv", "timestamp,x,y,z\n1000000,0,0,0\n");
  try {
    ReadTrajectory(dir + "/px4.csv");
    FAIL() << "timestamp read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("name the 'timestamp' column 't [us]'"), std::string::npos)
        << e.what();
  }
}

// Text logs compressed by gzip (Debian's gzip) read as the files themselves,
// by their data and their extension under ".gz"; gzip data cut short are an
// error that says so.
TEST(TrajectoryIo, GzipCompressedTextLogsReadAsThePlainOnes) {
  const std::string dir = ScratchDir("trajectory_gzip");
  const Trajectory helix = Helix(200);
  WriteTrajectory(dir + "/helix.tum", helix, "tum", false);
  const std::string euroc = SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  for (const std::string& plain :
       {euroc, SourcePath("datasets/flights/forest-0.16-seed1/flight.csv"), dir + "/helix.tum"}) {
    SCOPED_TRACE(plain);
    const std::string gz = dir + "/" + std::filesystem::path(plain).filename().string() + ".gz";
    ASSERT_EQ(std::system(("gzip -c '" + plain + "' > '" + gz + "'").c_str()), 0);
    TrajectoryReadSummary plain_summary, gz_summary;
    const Trajectory a = ReadTrajectory(plain, {}, &plain_summary);
    const Trajectory b = ReadTrajectory(gz, {}, &gz_summary);
    EXPECT_EQ(gz_summary.format, plain_summary.format);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.samples[i].t_s, b.samples[i].t_s) << i;
      ASSERT_EQ(a.samples[i].position_m, b.samples[i].position_m) << i;
      ASSERT_EQ(a.samples[i].velocity_mps, b.samples[i].velocity_mps) << i;
    }
  }
  const std::string gz = dir + "/euroc_V102_groundtruth.csv.gz";
  const std::string cut = dir + "/cut.csv.gz";
  WriteText(cut, test::Slurp(gz).substr(0, std::filesystem::file_size(gz) / 2));
  try {
    ReadTrajectory(cut);
    FAIL() << "a cut gzip file read";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), (cut + ": cut short (its gzip data end early)").c_str());
  }
}

// Nanosecond stamps in a TUM or eva CSV file (ORB-SLAM3 writes its EuRoC
// trajectories so): read as nanoseconds since the epoch, to the same
// seconds as the EuRoC reader's; a row in the other unit is a bad row.
TEST(TrajectoryIo, NanosecondStampsInTumAndCsvFilesReadAsEurocStamps) {
  const std::string dir = ScratchDir("trajectory_ns");
  const Trajectory euroc = ReadTrajectory(SourcePath("datasets/logs/euroc_V102_groundtruth.csv"));
  std::string tum, csv = "t,x,y,z\n";
  int rows = 0;
  std::ifstream in(SourcePath("datasets/logs/euroc_V102_groundtruth.csv"));
  for (std::string l; std::getline(in, l) && rows < 300;) {
    if (l.empty() || l[0] == '#') continue;
    ++rows;
    std::vector<std::string> f;
    std::stringstream fields(l);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    const std::string fraction = rows % 2 == 0 ? ".000000" : "";  // ORB-SLAM3 writes "%.6f".
    tum += f[0] + fraction + " " + f[1] + " " + f[2] + " " + f[3] + " " + f[5] + " " + f[6] + " " +
           f[7] + " " + f[4] + "\n";
    csv += f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "\n";
  }
  WriteText(dir + "/ns.tum", tum);
  WriteText(dir + "/ns.csv", csv);
  for (const char* file : {"ns.tum", "ns.csv"}) {
    SCOPED_TRACE(file);
    TrajectoryReadSummary summary;
    const Trajectory read = ReadTrajectory(dir + "/" + file, {}, &summary);
    EXPECT_TRUE(summary.nanosecond_stamps);
    ASSERT_EQ(read.size(), 300u);
    for (size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read.samples[i].t_s, euroc.samples[i].t_s) << i;
      EXPECT_EQ(read.samples[i].position_m, euroc.samples[i].position_m) << i;
    }
  }
  TrajectoryReadSummary seconds;
  ReadTrajectory(SourcePath("datasets/flights/forest-0.16-seed1/flight.csv"), {}, &seconds);
  EXPECT_FALSE(seconds.nanosecond_stamps);
  // A row in seconds among nanoseconds, and the other way round.
  WriteText(dir + "/mixed.tum",
            tum.substr(0, tum.find('\n') + 1) + "1403715524.95 0 0 0 0 0 0 1\n");
  WriteText(dir + "/mixed2.tum", "0.5 0 0 0 0 0 0 1\n" + tum);
  for (const auto& [file, why] : std::vector<std::pair<std::string, std::string>>{
           {"mixed.tum", "mixed.tum:2: the time stamp '1403715524.95' is not in nanoseconds"},
           {"mixed2.tum",
            "mixed2.tum:2: the time stamp '1403715524907143168' is in nanoseconds"}}) {
    try {
      ReadTrajectory(dir + "/" + file);
      ADD_FAILURE() << file;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

TEST(TrajectoryIo, ReadsTheEurocGroundTruth) {
  TrajectoryReadSummary summary;
  const Trajectory t =
      ReadTrajectory(SourcePath("datasets/logs/euroc_V102_groundtruth.csv"), {}, &summary);
  EXPECT_EQ(summary.format, "euroc");
  EXPECT_EQ(t.size(), 16702u);
  EXPECT_NEAR(t.duration_s(), 83.505, 1e-3);
  EXPECT_TRUE(t.has_velocity);
  EXPECT_EQ(t.velocity_source, "logged");
  // First row of the file.
  EXPECT_NEAR(t.samples[0].t_s, 1403715524.907143168, 1e-6);
  EXPECT_NEAR(t.samples[0].position_m.x(), 0.515356, 1e-9);
  EXPECT_NEAR(t.samples[0].orientation.w(), 0.161996, 1e-5);
  EXPECT_NEAR(t.samples[0].velocity_mps.y(), -0.009616, 1e-9);
  // The logged velocity agrees with the derivative of the logged positions.
  Trajectory positions_only = t;
  positions_only.has_velocity = false;
  DifferentiateTrajectory(&positions_only);
  double worst = 0.0;
  for (size_t i = 100; i + 100 < t.size(); i += 50) {
    worst = std::max(worst,
                     (positions_only.samples[i].velocity_mps - t.samples[i].velocity_mps).norm());
  }
  EXPECT_LT(worst, 0.1);  // m/s, on a flight up to about 1.5 m/s.
}

// EuRoC's Machine Hall sequences have their ground truth from a laser
// tracker, position alone (mav0/leica0/data.csv, "#timestamp [ns],p_RS_R_x
// [m],p_RS_R_y [m],p_RS_R_z [m]"): the shipped ground truth cut to those
// four columns reads as its positions, without an attitude.
TEST(TrajectoryIo, EurocLaserTrackerPositionsReadWithoutAttitude) {
  const std::string dir = ScratchDir("euroc_leica");
  const std::string full = SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  std::ifstream in(full);
  std::ofstream out(dir + "/data.csv");
  out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\r\n";  // The dataset's CRLF.
  std::string line;
  std::getline(in, line);  // Its header.
  while (std::getline(in, line)) {
    size_t end = 0;
    for (int field = 0; field < 4; ++field) end = line.find(',', end + 1);
    out << line.substr(0, end) << "\r\n";
  }
  out.close();
  TrajectoryReadSummary summary;
  TrajectoryReadOptions as_read;  // As eva log convert reads it.
  as_read.derive_missing = false;
  const Trajectory leica = ReadTrajectory(dir + "/data.csv", as_read, &summary);
  const Trajectory truth = ReadTrajectory(full);
  EXPECT_EQ(summary.format, "euroc");
  EXPECT_FALSE(leica.has_orientation);
  ASSERT_EQ(leica.size(), truth.size());
  for (size_t i = 0; i < leica.size(); ++i) {
    EXPECT_EQ(leica.samples[i].t_s, truth.samples[i].t_s);
    EXPECT_EQ(leica.samples[i].position_m, truth.samples[i].position_m);
  }
  // Written back as EuRoC: in leica0's layout, no attitude made up.
  WriteTrajectory(dir + "/written.csv", leica, "euroc");
  TrajectoryReadOptions as_euroc = as_read;
  as_euroc.format = "euroc";
  const Trajectory back = ReadTrajectory(dir + "/written.csv", as_euroc);
  EXPECT_FALSE(back.has_orientation);
  ASSERT_EQ(back.size(), leica.size());
  EXPECT_EQ(back.samples[7].position_m, leica.samples[7].position_m);
  EXPECT_EQ(test::Slurp(dir + "/written.csv").substr(0, 55),
            "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n");
  std::ofstream(dir + "/five.csv") << "#timestamp [ns],x,y,z,w\n1403715524907143168,1,2,3,4\n";
  try {
    ReadTrajectory(dir + "/five.csv");
    FAIL() << "five fields";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("five.csv:2: expected 4 fields (timestamp, p: leica0) or "
                                         "at least 8 (timestamp, p, q), found 5"),
              std::string::npos)
        << e.what();
  }
}

// EuRoC's Machine Hall bags hold the laser tracker's position as
// /leica/position, geometry_msgs/PointStamped: the shipped ground truth's
// first 500 positions so (tests/data/write_leica_bag.py, Debian's python3
// rosbag), and the same bag converted to MCAP, read as the CSV's positions.
TEST(TrajectoryIo, PointStampedTopicsReadAsPositionsWithoutAttitude) {
  const std::string dir = ScratchDir("leica_bag");
  const std::string euroc = SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  ASSERT_EQ(test::RunPython("write_leica_bag.py", "'" + euroc + "' " + dir + "/leica.bag"), 0);
  ASSERT_EQ(test::RunPython("bag_to_mcap.py", dir + "/leica.bag " + dir + "/leica.mcap"), 0);
  const Trajectory truth = ReadTrajectory(euroc);
  for (const std::string name : {"leica.bag", "leica.mcap"}) {
    SCOPED_TRACE(name);
    TrajectoryReadSummary summary;
    const Trajectory t = ReadTrajectory(dir + "/" + name, {}, &summary);
    EXPECT_EQ(summary.topic, "/leica/position");  // The only one eva reads.
    EXPECT_EQ(summary.message_type, "geometry_msgs/PointStamped");
    EXPECT_FALSE(t.has_orientation);
    ASSERT_EQ(t.size(), 500u);
    for (size_t i = 0; i < t.size(); ++i) {
      EXPECT_NEAR(t.samples[i].t_s, truth.samples[i].t_s, 1e-6);  // ROS time's seconds.
      EXPECT_EQ(t.samples[i].position_m, truth.samples[i].position_m);
    }
  }
}

TEST(TrajectoryIo, ReadsTheRotorsBag) {
  TrajectoryReadSummary summary;
  const Trajectory t =
      ReadTrajectory(SourcePath("datasets/logs/rotors_waypoint_example.bag"), {}, &summary);
  EXPECT_EQ(summary.topic, "/ground_truth/pose");  // The only PoseStamped topic.
  EXPECT_EQ(summary.message_type, "geometry_msgs/PoseStamped");
  EXPECT_EQ(summary.velocity_topic, "/ground_truth/twist");
  EXPECT_EQ(t.size(), 6577u);
  EXPECT_NEAR(t.samples.front().t_s, 0.38, 1e-9);
  EXPECT_NEAR(t.samples.back().t_s, 66.14, 1e-9);
  // The climb at t = 5.88 s (values read with python3 rosbag).
  const auto it = std::find_if(t.samples.begin(), t.samples.end(),
                               [](const TrajectorySample& s) { return s.t_s >= 5.88 - 1e-9; });
  ASSERT_NE(it, t.samples.end());
  EXPECT_NEAR(it->velocity_mps.z(), 0.904, 2e-3);
}

TEST(TrajectoryIo, ReadsABagWrittenByPythonRosbag) {
  const std::string dir = ScratchDir("trajectory_python_bag");
  const std::string bag = dir + "/test.bag";
  ASSERT_EQ(std::system(("/usr/bin/python3 '" + SourcePath("tests/data/write_test_bag.py") + "' '" +
                         bag + "'")
                            .c_str()),
            0);
  // Two odometry topics: the reader must be told which.
  try {
    ReadTrajectory(bag);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("several nav_msgs/Odometry topics"), std::string::npos);
  }
  TrajectoryReadOptions options;
  options.topic = "/vicon/odom";
  TrajectoryReadSummary summary;
  const Trajectory odom = ReadTrajectory(bag, options, &summary);
  ASSERT_EQ(odom.size(), 50u);
  EXPECT_NEAR(odom.samples[10].t_s, 100.5, 1e-9);
  EXPECT_LT((odom.samples[10].position_m - Eigen::Vector3d(0.5, 1.0, 0.5)).norm(), 1e-12);
  // Body-frame twist (2, -1, 0) at yaw pi/2 is (1, 2, 0) in the world.
  EXPECT_LT((odom.samples[10].velocity_mps - Eigen::Vector3d(1.0, 2.0, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(YawOf(odom.samples[10].orientation), M_PI / 2, 1e-12);
  // Derived acceleration of uniform motion: zero.
  EXPECT_EQ(odom.acceleration_source, "derived");
  EXPECT_LT(odom.samples[25].acceleration_mps2.norm(), 1e-6);

  options.topic = "/uav/pose";
  const Trajectory pose = ReadTrajectory(bag, options, &summary);
  EXPECT_EQ(summary.velocity_topic, "/uav/twist");
  ASSERT_EQ(pose.size(), 30u);
  EXPECT_NEAR(pose.samples[12].velocity_mps.x(), 2.4, 1e-12);
  EXPECT_NEAR(pose.samples[12].acceleration_mps2.x(), 2.0, 1e-6);  // Derived: exact on t^2.

  // Topic names match with or without the leading slash, as ROS resolves
  // them in the root namespace.
  options.topic = "vicon/odom";
  EXPECT_EQ(ReadTrajectory(bag, options, &summary).size(), 50u);
  EXPECT_EQ(summary.topic, "/vicon/odom");
  options.topic = "/groundtruth";
  options.derive_missing = false;
  EXPECT_EQ(ReadTrajectory(bag, options, &summary).size(), 5u);
  EXPECT_EQ(summary.topic, "groundtruth");
  options.derive_missing = true;

  options.topic = "/nope";
  try {
    ReadTrajectory(bag, options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no topic '/nope'"), std::string::npos) << m;
    EXPECT_NE(m.find("/vicon/odom (nav_msgs/Odometry)"), std::string::npos) << m;
  }
  options.topic = "/chatter";
  EXPECT_THROW(ReadTrajectory(bag, options), Error);
  // A truncated bag is an error, not a crash.
  const std::string bytes = test::Slurp(bag);
  WriteText(dir + "/truncated.bag", bytes.substr(0, bytes.size() / 2));
  options.topic = "/vicon/odom";
  EXPECT_THROW(ReadTrajectory(dir + "/truncated.bag", options), Error);
  WriteText(dir + "/garbage.bag", "not a bag at all\n");
  EXPECT_THROW(ReadTrajectory(dir + "/garbage.bag"), Error);
}

TEST(TrajectoryIo, BagsWrittenByEvaReadWithPythonRosbag) {
  const std::string dir = ScratchDir("trajectory_eva_bag");
  WriteTrajectory(dir + "/eva.bag", Helix(30), "bag", false, "/eva/odometry");
  const std::string script =
      "import rosbag; b = rosbag.Bag('" + dir +
      "/eva.bag'); m = [x for x in b.read_messages(topics=['/eva/odometry'])]; "
      "assert len(m) == 30, len(m); p = m[5].message.pose.pose.position; "
      "import math; t = m[5].message.header.stamp.to_sec(); "
      "assert abs(p.x - math.cos(1.3 * t)) < 1e-9 and abs(p.z - 0.2 * t) < 1e-9, (p, t)";
  EXPECT_EQ(std::system(("/usr/bin/python3 -c \"" + script + "\"").c_str()), 0);
}

// The official TUM RGB-D ground truth (freiburg2_desk) repeats a stamp: the
// first row stands, the others are dropped and counted, as evo reads it.
TEST(TrajectoryIo, RowsRepeatingAStampAreDroppedAndCounted) {
  const std::string dir = ScratchDir("trajectory_duplicates");
  WriteText(dir + "/dup.tum",
            "# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n1.5 1 0 0 0 0 0 1\n"
            "1.5 9 9 9 0 0 0 1\n2.0 2 0 0 0 0 0 1\n2.0 8 8 8 0 0 0 1\n2.0 7 7 7 0 0 0 1\n"
            "2.5 3 0 0 0 0 0 1\n");
  TrajectoryReadOptions options;
  options.derive_missing = false;
  TrajectoryReadSummary summary;
  const Trajectory t = ReadTrajectory(dir + "/dup.tum", options, &summary);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(summary.duplicate_stamps, 3);
  EXPECT_EQ(summary.bad_rows, 0);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_DOUBLE_EQ(t.samples[i].position_m.x(), static_cast<double>(i));  // The first of each.
  }
}

TEST(TrajectoryIo, BadRowsNameTheLineOrAreSkippedAndCounted) {
  const std::string dir = ScratchDir("trajectory_bad_rows");
  struct Case {
    std::string name, text, expected;
  };
  const std::string header = "# timestamp tx ty tz qx qy qz qw\n";
  const std::string good = "1.0 0 0 0 0 0 0 1\n";
  for (const Case& c : std::vector<Case>{
           {"columns.tum", header + good + "2.0 1 2 3 0 0 0\n3.0 0 0 0 0 0 0 1\n",
            "columns.tum:3: expected 8 fields"},
           {"nan.tum", header + good + "2.0 nan 0 0 0 0 0 1\n3.0 0 0 0 0 0 0 1\n",
            "nan.tum:3: field 2 'nan' is not a finite number"},
           {"decreasing.tum", header + "2.0 0 0 0 0 0 0 1\n" + good + "3.0 0 0 0 0 0 0 1\n",
            "decreasing.tum:3: decreasing time stamp"},
           {"word.csv", "t,x,y,z\n0,0,0,0\n1,0,zero,0\n2,0,0,0\n",
            "word.csv:3: field 3 'zero' is not a finite number"},
           {"ns.csv",
            "#timestamp, p_RS_R_x [m]\n1403715524907143168,0,0,0,1,0,0,0\n"
            "14037155249071432x8,0,0,0,1,0,0,0\n1403715524917143168,0,0,0,1,0,0,0\n",
            "ns.csv:3: the time stamp"},
       }) {
    SCOPED_TRACE(c.name);
    const std::string path = dir + "/" + c.name;
    WriteText(path, c.text);
    TrajectoryReadOptions options;
    options.derive_missing = false;
    try {
      ReadTrajectory(path, options);
      FAIL() << "expected an error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
    options.skip_bad_rows = true;
    TrajectoryReadSummary summary;
    const Trajectory t = ReadTrajectory(path, options, &summary);
    EXPECT_EQ(summary.bad_rows, 1);
    EXPECT_EQ(summary.rows, 2);
    EXPECT_EQ(t.size(), 2u);
    ASSERT_EQ(summary.bad_row_messages.size(), 1u);
    EXPECT_NE(summary.bad_row_messages[0].find(c.expected), std::string::npos);
  }
  WriteText(dir + "/empty.csv", "");
  EXPECT_THROW(ReadTrajectory(dir + "/empty.csv"), Error);
  WriteText(dir + "/one.tum", good);
  EXPECT_THROW(ReadTrajectory(dir + "/one.tum"), Error);
  WriteText(dir + "/noheader.csv", "0,0,0,0\n1,1,1,1\n");
  EXPECT_THROW(ReadTrajectory(dir + "/noheader.csv"), Error);
  EXPECT_THROW(ReadTrajectory(dir + "/missing.csv"), Error);
  WriteText(dir + "/log.xyz", good);
  EXPECT_THROW(ReadTrajectory(dir + "/log.xyz"), Error);
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

// Found by the fuzzer (tests/fuzz/regressions/rosbag): a bag whose odometry
// message does not deserialize (ros::serialization threw an exception eva did
// not catch).
TEST(TrajectoryIo, AMessageThatDoesNotDeserializeIsAnError) {
  const std::string bag = test::SourcePath("tests/fuzz/regressions/rosbag/message_overrun.bag");
  try {
    ReadTrajectory(bag);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bag + ": corrupt ROS1 bag message"), std::string::npos)
        << e.what();
  }
}

// Found by the fuzzer: the test bag with a chunk's, or a chunk index
// record's, length corrupted (rosbag_storage asked for 2.3 GB), a header field
// ending inside its header, an index entry past its chunk or inside a record
// (rosbag read past its buffers).
TEST(TrajectoryIo, RejectsABagRecordLongerThanTheFile) {
  for (const char* name :
       {"huge_header_length.bag", "huge_index_record.bag", "partial_header_field.bag",
        "index_offset_beyond_chunk.bag", "index_offset_inside_record.bag"}) {
    const std::string bag = test::SourcePath(std::string("tests/fuzz/regressions/rosbag/") + name);
    try {
      ReadTrajectory(bag);
      ADD_FAILURE() << "expected an error for " << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not a readable ROS1 bag (record at byte"),
                std::string::npos)
          << e.what();
    }
  }
}

// Chunks compressed with bz2 and lz4 (as `rosbag record --bz2/--lz4` writes
// them) read as the uncompressed bag does; eva decompresses them to check
// them before rosbag reads them.
TEST(TrajectoryIo, ReadsCompressedBags) {
  const std::string dir = ScratchDir("trajectory_compressed_bags");
  TrajectoryReadOptions options;
  options.topic = "/vicon/odom";
  std::vector<Trajectory> read;
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string bag = dir + "/" + compression + ".bag";
    ASSERT_EQ(std::system(("/usr/bin/python3 '" + SourcePath("tests/data/write_test_bag.py") +
                           "' '" + bag + "' " + compression)
                              .c_str()),
              0);
    read.push_back(ReadTrajectory(bag, options));
    ASSERT_EQ(read.back().size(), 50u) << compression;
  }
  EXPECT_NE(test::Slurp(dir + "/none.bag"), test::Slurp(dir + "/bz2.bag"));
  for (size_t k = 1; k < read.size(); ++k) {
    for (size_t i = 0; i < read[0].size(); ++i) {
      EXPECT_EQ(read[k].samples[i].t_s, read[0].samples[i].t_s);
      EXPECT_EQ(read[k].samples[i].position_m, read[0].samples[i].position_m);
      EXPECT_EQ(read[k].samples[i].velocity_mps, read[0].samples[i].velocity_mps);
    }
  }
}

// An index entry moved one byte into its message record, in an uncompressed
// and in compressed chunks: refused, naming the record (rosbag would parse
// the message header from the wrong bytes and read past its buffer).
TEST(TrajectoryIo, RejectsAnIndexEntryInsideARecordOfAnyChunk) {
  const std::string dir = ScratchDir("trajectory_shifted_index");
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string bag = dir + "/" + compression + ".bag";
    const std::string shifted = dir + "/" + compression + "_shifted.bag";
    ASSERT_EQ(std::system(("/usr/bin/python3 '" + SourcePath("tests/data/write_test_bag.py") +
                           "' '" + bag + "' " + compression + " && /usr/bin/python3 '" +
                           SourcePath("tests/data/shift_bag_index_entry.py") + "' '" + bag + "' '" +
                           shifted + "'")
                              .c_str()),
              0);
    try {
      ReadTrajectory(shifted);
      ADD_FAILURE() << "expected an error for " << compression;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(shifted + ": not a readable ROS1 bag (record at byte"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("index entry not at a record of its chunk"),
                std::string::npos)
          << e.what();
    }
  }
}

// A compressed chunk whose bytes are damaged does not decompress: an error
// naming the chunk, not whatever the decompressor produced.
TEST(TrajectoryIo, RejectsADamagedCompressedChunk) {
  const std::string dir = ScratchDir("trajectory_damaged_chunk");
  const std::string bag = dir + "/bz2.bag";
  ASSERT_EQ(std::system(("/usr/bin/python3 '" + SourcePath("tests/data/write_test_bag.py") + "' '" +
                         bag + "' bz2")
                            .c_str()),
            0);
  std::string bytes = test::Slurp(bag);
  const size_t stream = bytes.find("BZh");  // The chunk's bz2 stream.
  ASSERT_NE(stream, std::string::npos);
  bytes[stream + 40] = static_cast<char>(bytes[stream + 40] ^ 0x5a);
  WriteText(dir + "/damaged.bag", bytes);
  try {
    ReadTrajectory(dir + "/damaged.bag");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bz2 chunk that does not decompress to its size"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eva
