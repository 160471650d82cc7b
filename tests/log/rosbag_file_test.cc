// ROS1 bags without a usable index (rosbag_file.h): recordings that were not
// closed, written by Debian's python3 rosbag (tests/data/unclosed_bag.py)
// and by rosbag_storage's C++ writer killed mid-chunk, and bags cut short.
// The reference is rosbag's own reindex of a copy, read through the index
// it wrote, and the whole bag's messages of which a recovery is a prefix.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

Trajectory Read(const std::string& path, const std::string& topic, bool skip_bad_rows,
                TrajectoryReadSummary* summary = nullptr) {
  TrajectoryReadOptions options;
  options.topic = topic;
  options.derive_missing = false;
  options.skip_bad_rows = skip_bad_rows;
  return ReadTrajectory(path, options, summary);
}

void ExpectSameSamples(const Trajectory& a, const Trajectory& b, size_t count) {
  ASSERT_GE(a.size(), count);
  ASSERT_GE(b.size(), count);
  for (size_t i = 0; i < count; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a.samples[i].t_s, b.samples[i].t_s);
    EXPECT_EQ(a.samples[i].position_m, b.samples[i].position_m);
    EXPECT_EQ(a.samples[i].orientation.coeffs(), b.samples[i].orientation.coeffs());
    EXPECT_EQ(a.samples[i].velocity_mps, b.samples[i].velocity_mps);
  }
}

// A bag without a usable index: an error naming it and the way out; with
// skip_bad_rows its whole chunks, one bad row saying what was kept, and
// `eva log info` saying so too. Returns what was read.
Trajectory ReadRecovered(const std::string& bag, const std::string& topic, const std::string& why) {
  SCOPED_TRACE(bag);
  try {
    Read(bag, topic, false);
    ADD_FAILURE() << "no error for " << bag;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bag + ": a ROS1 bag without a usable index"), std::string::npos) << what;
    EXPECT_NE(what.find("--skip-bad-rows"), std::string::npos) << what;
  }
  TrajectoryReadSummary summary;
  Trajectory read = Read(bag, topic, true, &summary);
  EXPECT_EQ(summary.bad_rows, 1);
  EXPECT_NE(summary.bad_row_messages.at(0).find(why), std::string::npos)
      << summary.bad_row_messages.at(0);
  std::string said;
  for (const auto& [key, value] : ReadLogInfo(bag).info) {
    if (key == "truncated") said = value;
  }
  EXPECT_NE(said.find(why), std::string::npos) << said;
  for (const LogTopicInfo& t : ReadLogInfo(bag).topics) {
    if (t.name == topic) {
      EXPECT_EQ(t.count, static_cast<int64_t>(read.size()));
    }
  }
  return read;
}

// rosbag's own reindex of a copy of `bag`.
Trajectory Reindexed(const std::string& bag, const std::string& topic) {
  const std::string copy = bag + ".reindexed.bag";
  EXPECT_EQ(test::RunPython("unclosed_bag.py", "--reindex '" + bag + "' '" + copy + "'"), 0);
  return Read(copy, topic, false);
}

TEST(RosbagFile, AnUnclosedRecordingReadsAsRosbagReindexRebuildsIt) {
  const std::string dir = test::ScratchDir("rosbag_unclosed");
  // The reindexed copies go to TMPDIR, and are removed after reading.
  const std::string tmp = dir + "/tmp";
  fs::create_directories(tmp);
  setenv("TMPDIR", tmp.c_str(), 1);
  for (const char* compression : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    const std::string bag = dir + "/" + compression + ".bag";
    ASSERT_EQ(test::RunPython("unclosed_bag.py", "'" + bag + "' " + compression), 0);
    const Trajectory read =
        ReadRecovered(bag, "/odom", "no index (a recording that was not closed)");
    const Trajectory reference = Reindexed(bag, "/odom");
    EXPECT_EQ(read.size(), reference.size());
    ExpectSameSamples(read, reference, reference.size());
    // Of the 200 messages, the chunk being written when it stopped is lost.
    EXPECT_GT(read.size(), 150u);
    EXPECT_LT(read.size(), 200u);
    EXPECT_LT((read.samples[7].position_m - Eigen::Vector3d(0.7, 0.98, 1.0)).norm(), 1e-12);
  }
  EXPECT_TRUE(fs::is_empty(tmp));
  // fuzz_rosbag: a bag whose reindexed copy rosbag cannot open (a connection
  // header without '='): an error, and the copy removed all the same.
  try {
    ReadLogInfo(test::SourcePath("tests/fuzz/regressions/rosbag/unreadable_reindexed_copy.bag"));
    ADD_FAILURE() << "no error for the unreadable copy";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable ROS1 bag"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(tmp));
  setenv("TMPDIR", (dir + "/nowhere").c_str(), 1);
  try {
    Read(dir + "/none.bag", "/odom", true);
    ADD_FAILURE() << "no error without a temporary folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(TMPDIR sets where it is written)"), std::string::npos)
        << e.what();
  }
  unsetenv("TMPDIR");
}

// rosbag_storage's C++ writer (what `rosbag record` writes with) killed
// while its chunk is open: the chunk's header is written with size 0 and its
// records follow it; the whole chunks before it are kept.
TEST(RosbagFile, ARecorderKilledMidChunkKeepsItsWholeChunks) {
  const std::string dir = test::ScratchDir("rosbag_killed");
  const std::string bag = dir + "/killed.bag";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rosbag::Bag out(bag, rosbag::bagmode::Write);
    out.setChunkThreshold(8192);
    for (int i = 0; i < 300; ++i) {
      nav_msgs::Odometry m;
      m.header.stamp = ros::Time(20.0 + 0.01 * i);
      m.header.frame_id = "world";
      m.pose.pose.position.x = 0.5 * i;
      m.pose.pose.orientation.w = 1.0;
      out.write("/odom", m.header.stamp, m);
    }
    _exit(0);  // No close: the open chunk unfinished, no index.
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const Trajectory read = ReadRecovered(bag, "/odom", "no index (a recording that was not closed)");
  const Trajectory reference = Reindexed(bag, "/odom");
  EXPECT_EQ(read.size(), reference.size());
  ExpectSameSamples(read, reference, reference.size());
  EXPECT_GT(read.size(), 200u);
  EXPECT_LT(read.size(), 300u);
  EXPECT_EQ(read.samples[10].position_m.x(), 5.0);
}

TEST(RosbagFile, ABagCutShortReadsItsWholeChunks) {
  const std::string dir = test::ScratchDir("rosbag_cut");
  const std::string rotors = test::SourcePath("datasets/logs/rotors_waypoint_example.bag");
  const std::string topic = "/ground_truth/pose";
  const Trajectory whole = Read(rotors, topic, false);
  ASSERT_EQ(whole.size(), 6577u);
  const std::string bytes = test::Slurp(rotors);
  // Its three chunks end at bytes 870053, 1738892 and 2607791 (each with
  // its index records), its index starts at 2607839.
  size_t previous = 0;
  for (const size_t at : {size_t{1500000}, size_t{2500000}, bytes.size() - 2000}) {
    SCOPED_TRACE(at);
    const std::string cut = dir + "/cut" + std::to_string(at) + ".bag";
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, at);
    const Trajectory read = ReadRecovered(cut, topic, "its index cut off (the file cut short)");
    ExpectSameSamples(read, whole, read.size());
    EXPECT_GT(read.size(), previous);
    previous = read.size();
    // rosbag's reindex drops the last whole chunk when unused bytes follow
    // its index records, as in this bag: compared where it keeps them.
    if (at < 2607791) {
      const Trajectory reference = Reindexed(cut, topic);
      EXPECT_EQ(read.size(), reference.size());
    } else {
      EXPECT_EQ(read.size(), whole.size());
    }
  }
  // Cut within the first chunk: nothing whole, no topic.
  const std::string early = dir + "/early.bag";
  std::ofstream(early, std::ios::binary) << bytes.substr(0, 500000);
  EXPECT_THROW(Read(early, topic, true), Error);
}

}  // namespace
}  // namespace eva
