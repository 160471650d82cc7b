// ROS1's `rostopic echo -b BAG -p TOPIC` CSV, written by Debian's rostopic
// itself from bags Debian's python3 rosbag wrote (and the shipped RotorS
// bag), read as Debian's rosbag_storage reads the bags: every pose type eva
// reads, odometry with its twist.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

using test::ScratchDir;
using test::SourcePath;

Trajectory Read(const std::string& path, const std::string& topic = "") {
  TrajectoryReadOptions options;
  options.topic = topic;
  options.derive_missing = false;
  return ReadTrajectory(path, options);
}

// rostopic's CSV of `topic` of `bag`, at `csv`.
void Echo(const std::string& bag, const std::string& topic, const std::string& csv) {
  ASSERT_EQ(std::system(("/usr/bin/rostopic echo -b '" + bag + "' -p " + topic + " > '" + csv +
                         "' 2> /dev/null")
                            .c_str()),
            0);
}

TEST(RostopicCsv, EveryPoseTypeReadsAsTheBagItWasEchoedFrom) {
  const std::string dir = ScratchDir("rostopic_csv");
  const std::string written = dir + "/written.bag", types = dir + "/types.bag";
  ASSERT_EQ(test::RunPython("write_test_bag.py", "'" + written + "'"), 0);
  ASSERT_EQ(test::RunPython("write_pose_types_bag.py", "'" + types + "'"), 0);
  ASSERT_EQ(test::RunPython("write_leica_bag.py", "'" +
                                                      SourcePath("datasets/logs/"
                                                                 "euroc_V102_groundtruth.csv") +
                                                      "' " + dir + "/leica.bag 200"),
            0);
  struct Case {
    std::string bag, topic;
    bool velocity, orientation;
  };
  for (const Case& c :
       {Case{written, "/vicon/odom", true, true}, Case{written, "/uav/pose", false, true},
        Case{types, "/mocap/transform", false, true}, Case{types, "/amcl_pose", false, true},
        Case{dir + "/leica.bag", "/leica/position", false, false},
        Case{SourcePath("datasets/logs/rotors_waypoint_example.bag"), "/ground_truth/pose", false,
             true}}) {
    SCOPED_TRACE(c.topic);
    const std::string csv = dir + "/echo.csv";
    Echo(c.bag, c.topic, csv);
    TrajectoryReadSummary summary;
    TrajectoryReadOptions options;
    options.derive_missing = false;
    const Trajectory echoed = ReadTrajectory(csv, options, &summary);
    const Trajectory bag = Read(c.bag, c.topic);
    EXPECT_EQ(summary.format, "rostopic");
    EXPECT_EQ(echoed.has_velocity, c.velocity);
    EXPECT_EQ(echoed.has_orientation, c.orientation);
    ASSERT_EQ(echoed.size(), bag.size());
    ASSERT_GT(echoed.size(), 10u);
    for (size_t i = 0; i < echoed.size(); ++i) {
      EXPECT_NEAR(echoed.samples[i].t_s, bag.samples[i].t_s, 1e-6) << i;  // ROS time's seconds.
      EXPECT_EQ(echoed.samples[i].position_m, bag.samples[i].position_m) << i;
      EXPECT_LE(echoed.samples[i].orientation.angularDistance(bag.samples[i].orientation), 1e-15)
          << i;
      if (c.velocity) {
        EXPECT_LE((echoed.samples[i].velocity_mps - bag.samples[i].velocity_mps).norm(), 1e-15)
            << i;
      }
    }
  }
  // A type eva does not read, and a row cut short.
  const auto expect_error = [](const std::string& path, const std::string& expected) {
    try {
      Read(path);
      FAIL() << "no error, expected: " << expected;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  Echo(written, "/chatter", dir + "/chatter.csv");
  expect_error(dir + "/chatter.csv", "chatter.csv:1: a rostopic CSV of none of the types");
  std::string text = test::Slurp(dir + "/echo.csv");
  const size_t third = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
  text.erase(text.rfind(',', third), third - text.rfind(',', third));
  std::ofstream(dir + "/cut.csv") << text;
  expect_error(dir + "/cut.csv", "cut.csv:3: expected 11 fields, as the header, found 10");
  // A header naming a field twice (fuzz_rostopic: rows as long as the names
  // that differ were read past their end): the first is read, rows are as
  // long as the header.
  std::ofstream(dir + "/twice.csv")
      << "%time,field.point.x,field.point.y,field.point.z,field.point.x\n"
         "1000000000,1,2,3,9\n2000000000,4,5,6,9\n3000000000,7,8\n";
  TrajectoryReadOptions skip;
  skip.skip_bad_rows = true;
  skip.derive_missing = false;
  TrajectoryReadSummary summary;
  const Trajectory twice = ReadTrajectory(dir + "/twice.csv", skip, &summary);
  ASSERT_EQ(twice.size(), 2u);
  EXPECT_EQ(twice.samples[1].position_m, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(summary.bad_rows, 1);
}

}  // namespace
}  // namespace eva
