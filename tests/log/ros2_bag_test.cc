// ROS 2 bags (sqlite3 and MCAP) and TF, on the files rosbag2 wrote for evo's
// tests (tests/data/logs): odometry and poses against an independent
// decoder (tests/data/ros2_reference.py, Python), TF chains against the same
// recording as a ROS1 bag (read by Debian's rosbag_storage), MCAP chunks
// recompressed with lz4 and without a summary by tests/data/recompress_mcap.py,
// eva's own MCAP read back by the Python decoder, bags compressed as rosbag2
// compresses them (tests/data/compress_ros2_bag.py), bags with a camera topic
// added (tests/data/add_bulk_topic.py), ROS1 bags converted to MCAP
// (tests/data/bag_to_mcap.py), and malformed files.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>

#include "cdr.h"
#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "helix.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;
using test::SourcePath;

const std::string kMcap = "tests/data/logs/evo_nav2_turtlebot.mcap";
const std::string kTfFolder = "tests/data/logs/evo_tf_example";
const std::string kTfBag = "tests/data/logs/evo_tf_example.bag";

Trajectory Read(const std::string& path, const std::string& topic,
                TrajectoryReadSummary* summary = nullptr) {
  TrajectoryReadOptions options;
  options.topic = topic;
  options.derive_missing = false;
  return ReadTrajectory(path, options, summary);
}

// The Python decoder's CSV of `topic` (read with eva's CSV reader).
Trajectory Reference(const std::string& bag, const std::string& topic, const std::string& kind,
                     const std::string& dir) {
  const std::string csv =
      dir + "/reference" + std::to_string(std::hash<std::string>()(topic)) + ".csv";
  EXPECT_EQ(test::RunPython("ros2_reference.py",
                            "'" + bag + "' '" + topic + "' " + kind + " '" + csv + "'"),
            0);
  return Read(csv, "");
}

void ExpectSame(const Trajectory& a, const Trajectory& b, bool velocity, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(a.samples[i].t_s, b.samples[i].t_s, 1e-9);
    EXPECT_LE((a.samples[i].position_m - b.samples[i].position_m).norm(), tol);
    EXPECT_LE(a.samples[i].orientation.angularDistance(b.samples[i].orientation), tol);
    if (velocity) {
      EXPECT_LE((a.samples[i].velocity_mps - b.samples[i].velocity_mps).norm(), tol);
    }
  }
}

TEST(Ros2Bag, OdometryAndPosesAreWhatAnIndependentDecoderReads) {
  const std::string dir = ScratchDir("ros2_reference");
  struct Case {
    std::string topic, kind, type;
    size_t count;
  };
  for (const Case& c :
       {Case{"/odom", "odometry", "nav_msgs/Odometry", 2639},
        Case{"/amcl_pose", "pose", "geometry_msgs/PoseWithCovarianceStamped", 135}}) {
    SCOPED_TRACE(c.topic);
    TrajectoryReadSummary summary;
    const Trajectory ours = Read(SourcePath(kMcap), c.topic, &summary);
    EXPECT_EQ(summary.format, "mcap");
    EXPECT_EQ(summary.message_type, c.type);
    EXPECT_EQ(ours.size(), c.count);
    ExpectSame(ours, Reference(SourcePath(kMcap), c.topic, c.kind, dir), c.kind == "odometry",
               1e-9);
    EXPECT_EQ(ours.has_velocity, c.kind == "odometry");
  }
  // Without the slash, as ROS resolves it.
  EXPECT_EQ(Read(SourcePath(kMcap), "odom").size(), 2639u);
}

TEST(Ros2Bag, LinearScansAndLz4OrUncompressedChunksReadTheSame) {
  const std::string dir = ScratchDir("ros2_recompressed");
  const Trajectory original = Read(SourcePath(kMcap), "/odom");
  for (const char* compression : {"lz4", "zstd", "none"}) {
    SCOPED_TRACE(compression);
    const std::string path = dir + "/" + std::string(compression) + ".mcap";
    ASSERT_EQ(test::RunPython("recompress_mcap.py",
                              "'" + SourcePath(kMcap) + "' '" + path + "' " + compression),
              0);
    ExpectSame(Read(path, "/odom"), original, true, 0.0);
    EXPECT_EQ(ReadLogInfo(path).topics.size(), 4u);
  }
}

TEST(Ros2Bag, TfFromTheSqliteBagIsTheTfOfTheRos1Bag) {
  const Trajectory ros1 = Read(SourcePath(kTfBag), "/tf:odom.base_link");
  EXPECT_EQ(ros1.size(), 517u);
  // The folder, the .db3 alone, and the topic without its slash.
  for (const std::string& path :
       {SourcePath(kTfFolder), SourcePath(kTfFolder + "/tf_example.db3")}) {
    SCOPED_TRACE(path);
    TrajectoryReadSummary summary;
    const Trajectory ros2 = Read(path, "tf:odom.base_link", &summary);
    EXPECT_EQ(summary.format, "bag2");
    ExpectSame(ros2, ros1, false, 1e-9);
  }
  // odom -> base_link goes through base_footprint and the static
  // base_footprint -> base_link: a constant transform from the one to the other.
  const Trajectory footprint = Read(SourcePath(kTfBag), "/tf:odom.base_footprint");
  ASSERT_EQ(footprint.size(), ros1.size());
  const auto pose = [](const TrajectorySample& s) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = s.orientation.toRotationMatrix();
    x.translation() = s.position_m;
    return x;
  };
  const Eigen::Isometry3d offset = pose(footprint.samples[0]).inverse() * pose(ros1.samples[0]);
  double worst = 0.0;
  for (size_t i = 0; i < ros1.size(); ++i) {
    const Eigen::Isometry3d x = pose(footprint.samples[i]).inverse() * pose(ros1.samples[i]);
    worst = std::max(worst, (x.matrix() - offset.matrix()).norm());
  }
  EXPECT_LT(worst, 1e-12);
  // The reverse chain is the inverse.
  const Trajectory reverse = Read(SourcePath(kTfBag), "/tf:base_link.odom");
  ASSERT_EQ(reverse.size(), ros1.size());
  for (size_t i = 0; i < ros1.size(); i += 50) {
    EXPECT_TRUE((pose(reverse.samples[i]) * pose(ros1.samples[i])).matrix().isIdentity(1e-12));
  }
  // log info lists the transforms.
  const LogInfo info = ReadLogInfo(SourcePath(kTfFolder));
  ASSERT_EQ(info.tf_edges.size(), 2u);
  EXPECT_EQ(info.tf_edges[1].parent, "odom");
  EXPECT_EQ(info.tf_edges[1].child, "base_footprint");
  EXPECT_EQ(info.tf_edges[1].count, 517);
  EXPECT_TRUE(info.tf_edges[0].fixed);
}

// tf1 wrote frame ids with a leading slash, which tf2 drops: a bag whose /tf
// (tf1's tf/tfMessage) says "/odom" -> "/base_footprint" and whose
// /tf_static says "base_footprint" -> "base_link"
// (tests/data/slash_tf_frames.py) holds one tree, read as the bag without
// the slashes.
TEST(Ros2Bag, TfFrameIdsWithALeadingSlashAreTheFramesWithout) {
  const std::string dir = ScratchDir("tf_slashes");
  const std::string bag = dir + "/slashes.bag";
  ASSERT_EQ(test::RunPython("slash_tf_frames.py", "'" + SourcePath(kTfBag) + "' '" + bag + "'"), 0);
  const Trajectory plain = Read(SourcePath(kTfBag), "/tf:odom.base_link");
  ASSERT_EQ(plain.size(), 517u);
  for (const char* topic : {"/tf:odom.base_link", "/tf:/odom./base_link"}) {
    SCOPED_TRACE(topic);
    ExpectSame(Read(bag, topic), plain, false, 0.0);
  }
  const LogInfo info = ReadLogInfo(bag);
  ASSERT_EQ(info.topics.at(0).type, "tf/tfMessage");
  ASSERT_EQ(info.tf_edges.size(), 2u);
  EXPECT_EQ(info.tf_edges[1].parent, "odom");
  EXPECT_EQ(info.tf_edges[1].child, "base_footprint");
}

// map -> base_link: the dynamic map -> odom (AMCL, about 10 Hz) interpolated
// at the stamps of the dynamic odom -> base_link (about 27 Hz).
TEST(Ros2Bag, ATfChainOfTwoDynamicTransformsInterpolatesTheFirst) {
  const Trajectory chain = Read(SourcePath(kMcap), "/tf:map.base_link");
  const Trajectory map_odom = Read(SourcePath(kMcap), "/tf:map.odom");
  const Trajectory odom_base = Read(SourcePath(kMcap), "/tf:odom.base_link");
  ASSERT_EQ(chain.size(), odom_base.size());
  int checked = 0;
  for (size_t i = 0; i < chain.size(); i += 37) {
    const double t = chain.samples[i].t_s;
    EXPECT_EQ(t, odom_base.samples[i].t_s);
    const auto hi =
        std::lower_bound(map_odom.samples.begin(), map_odom.samples.end(), t,
                         [](const TrajectorySample& s, double time) { return s.t_s < time; });
    if (hi == map_odom.samples.begin() || hi == map_odom.samples.end()) continue;
    const TrajectorySample& a = *(hi - 1);
    const TrajectorySample& b = *hi;
    const double u = (t - a.t_s) / (b.t_s - a.t_s);
    const Eigen::Vector3d p = a.position_m + u * (b.position_m - a.position_m);
    const Eigen::Quaterniond q = a.orientation.slerp(u, b.orientation);
    const Eigen::Vector3d expected = p + q * odom_base.samples[i].position_m;
    EXPECT_LT((chain.samples[i].position_m - expected).norm(), 1e-9);
    EXPECT_LT(chain.samples[i].orientation.angularDistance(q * odom_base.samples[i].orientation),
              1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 60);
}

TEST(Ros2Bag, EvasMcapReadsBackAndWithTheIndependentDecoder) {
  const std::string dir = ScratchDir("ros2_eva_mcap");
  const Trajectory helix = test::Helix(120);
  WriteTrajectory(dir + "/helix.mcap", helix, "mcap", false, "/eva/odometry");
  TrajectoryReadSummary summary;
  const Trajectory back = Read(dir + "/helix.mcap", "", &summary);
  EXPECT_EQ(summary.topic, "/eva/odometry");
  ExpectSame(back, helix, true, 1e-12);
  ExpectSame(Reference(dir + "/helix.mcap", "/eva/odometry", "odometry", dir), helix, true, 1e-9);
  // Detected by its first bytes under another name.
  fs::copy_file(dir + "/helix.mcap", dir + "/helix.data");
  EXPECT_EQ(ReadLogInfo(dir + "/helix.data").format, "mcap");
}

void ExpectError(const std::string& path, const std::string& topic, const std::string& expected) {
  try {
    Read(path, topic);
    FAIL() << "no error for " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fs::path(path).filename().string()), std::string::npos) << what;
    EXPECT_NE(what.find(expected), std::string::npos) << what;
  }
}

TEST(Ros2Bag, MalformedBagsAreErrorsNamingTheFileAndTheProblem) {
  const std::string dir = ScratchDir("ros2_malformed");
  int bags = 0;
  for (const test::CorruptLog& log : test::WriteCorruptLogs(dir)) {
    if (fs::path(log.path).extension() == ".ulg") continue;  // ulog_test.cc
    SCOPED_TRACE(log.name);
    ExpectError(log.path, log.topic, log.expected);
    ++bags;
  }
  EXPECT_EQ(bags, 9);
  const std::string cut = dir + "/cut.mcap";
  std::ofstream(cut, std::ios::binary)
      << test::Slurp(SourcePath(kMcap)).substr(0, fs::file_size(SourcePath(kMcap)) / 2);
  ExpectError(cut, "/odom", "cut.mcap");
  // fuzz_mcap: a chunk cut short declaring 4 GB of records, of which 150
  // bytes are there; it asked for the 4 GB (an out-of-memory under the
  // fuzzer): the process's peak memory must not grow by them.
  const std::string huge = SourcePath("tests/fuzz/regressions/mcap/cut_chunk_huge_length.mcap");
  const auto peak_kib = [] {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<int64_t>(usage.ru_maxrss);  // KiB on Linux.
  };
  const int64_t peak_before_kib = peak_kib();
  bool said = false;
  for (const auto& [key, value] : ReadLogInfo(huge).info) {
    said = said || (key == "truncated" && value.find("cut short in the chunk at byte 32") == 0);
  }
  EXPECT_TRUE(said);
  EXPECT_LT(peak_kib() - peak_before_kib, 64 << 10);
  TrajectoryReadOptions skip;
  skip.skip_bad_rows = true;
  EXPECT_THROW(ReadTrajectory(huge, skip), Error);  // It holds no message.
  // A folder whose recording was not closed: its storage files, no metadata.
  const std::string unclosed = dir + "/unclosed";
  fs::create_directories(unclosed);
  fs::copy_file(SourcePath(kMcap), unclosed + "/unclosed_0.mcap");
  ExpectError(unclosed, "/odom",
              "without metadata.yaml is not a ROS 2 bag (rosbag2 writes it when it closes a "
              "recording: read the folder's storage files one by one, e.g. " +
                  unclosed + "/unclosed_0.mcap)");
  ExpectError(SourcePath(kTfBag), "/tf:odom.nowhere", "no TF frame 'nowhere'");
  ExpectError(SourcePath(kTfBag), "/tf:base_footprint.base_link", "holds no dynamic transform");
  ExpectError(SourcePath(kMcap), "/cmd_vel", "no topic '/cmd_vel'");
}

// Reads the first `bytes` of `from` into `to` (a recording cut short).
void WritePrefix(const std::string& from, const std::string& to, size_t bytes) {
  std::ofstream(to, std::ios::binary) << test::Slurp(from).substr(0, bytes);
}

TEST(Ros2Bag, AnMcapFileCutShortIsReadUpToTheCutWithSkipBadRows) {
  const std::string dir = ScratchDir("ros2_cut");
  const std::string mcap = SourcePath(kMcap);
  const Trajectory whole = Read(mcap, "/odom");
  TrajectoryReadOptions skip;
  skip.topic = "/odom";
  skip.derive_missing = false;
  skip.skip_bad_rows = true;
  // What is read of a cut file: what the independent decoder reads of it, a
  // prefix of the whole file's messages, and one bad row naming the cut.
  const auto read_cut = [&](const std::string& cut) {
    SCOPED_TRACE(cut);
    ExpectError(cut, "/odom", "truncated MCAP file");
    TrajectoryReadSummary summary;
    const Trajectory read = ReadTrajectory(cut, skip, &summary);
    EXPECT_EQ(summary.bad_rows, 1);
    EXPECT_NE(summary.bad_row_messages.at(0).find("cut short"), std::string::npos);
    ExpectSame(read, Reference(cut, "/odom", "odometry", dir), true, 1e-9);
    EXPECT_LE(read.size(), whole.size());
    for (size_t i = 0; i < std::min(read.size(), whole.size()); ++i) {
      EXPECT_EQ(read.samples[i].t_s, whole.samples[i].t_s) << i;
      EXPECT_EQ(read.samples[i].position_m, whole.samples[i].position_m) << i;
    }
    bool said = false;
    for (const auto& [key, value] : ReadLogInfo(cut).info) said = said || key == "truncated";
    EXPECT_TRUE(said);
    return read.size();
  };
  // rosbag2 wrote every message into one zstd chunk (bytes 58 to 362517),
  // followed by message indexes and the summary: cuts in the chunk read its
  // messages up to the cut (more the later the cut), cuts after it all.
  size_t previous = 0;
  for (const size_t bytes : {50000, 180000, 300000, 400000, 504000}) {
    const std::string cut = dir + "/cut" + std::to_string(bytes) + ".mcap";
    WritePrefix(mcap, cut, bytes);
    const size_t read = read_cut(cut);
    if (bytes < 362517) {
      EXPECT_GT(read, previous) << bytes;
      EXPECT_LT(read, whole.size()) << bytes;
    } else {
      EXPECT_EQ(read, whole.size()) << bytes;
    }
    previous = read;
  }
  // lz4 and uncompressed chunks cut in their middle.
  for (const char* compression : {"lz4", "none"}) {
    SCOPED_TRACE(compression);
    const std::string path = dir + "/" + std::string(compression) + ".mcap";
    ASSERT_EQ(test::RunPython("recompress_mcap.py", "'" + mcap + "' '" + path + "' " + compression),
              0);
    const std::string cut = dir + "/" + std::string(compression) + "_cut.mcap";
    WritePrefix(path, cut, fs::file_size(path) / 2);
    const size_t read = read_cut(cut);
    EXPECT_GT(read, whole.size() / 4);
    EXPECT_LT(read, whole.size());
  }
}

// The key's value in the bag's log info, "" without it.
std::string InfoValue(const std::string& path, const std::string& key) {
  for (const auto& [k, value] : ReadLogInfo(path).info) {
    if (k == key) return value;
  }
  return "";
}

// Runs `sql` on the sqlite3 file at `path`.
void ExecuteSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

// Replaces `from` by `to` in the file at `path`.
void ReplaceInFile(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = test::Slurp(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  std::ofstream(path) << text.replace(at, from.size(), to);
}

TEST(Ros2Bag, BagsRosbag2CompressedWithZstdReadAsTheUncompressedOnes) {
  const std::string dir = ScratchDir("ros2_zstd");
  // The decompressed copies go to TMPDIR, and are removed with the bag.
  const std::string tmp = dir + "/tmp";
  fs::create_directories(tmp);
  setenv("TMPDIR", tmp.c_str(), 1);
  const auto compress = [&](const std::string& folder, const std::string& mode,
                            const std::string& name) {
    const std::string out = dir + "/" + name;
    EXPECT_EQ(test::RunPython("compress_ros2_bag.py", "'" + folder + "' '" + out + "' " + mode), 0);
    return out;
  };
  const std::string tf = "/tf:odom.base_link";
  const Trajectory plain = Read(SourcePath(kTfFolder), tf);
  ASSERT_EQ(plain.size(), 517u);
  EXPECT_EQ(InfoValue(SourcePath(kTfFolder), "compression"), "");
  const std::string by_file = compress(SourcePath(kTfFolder), "file", "by_file");
  const std::string by_message = compress(SourcePath(kTfFolder), "message", "by_message");
  // The folders, the compressed file alone, and the .db3 of compressed
  // messages alone (no metadata.yaml says so: its messages do).
  for (const std::string& path :
       {by_file, by_file + "/tf_example.db3.zstd", by_message, by_message + "/tf_example.db3"}) {
    SCOPED_TRACE(path);
    TrajectoryReadSummary summary;
    ExpectSame(Read(path, tf, &summary), plain, false, 0.0);
    EXPECT_EQ(summary.format, "bag2");
    EXPECT_EQ(InfoValue(path, "compression"), path.find("by_file") != std::string::npos
                                                  ? "zstd, each file (1 of 1 decompressed into "
                                                    "TMPDIR)"
                                                  : "zstd, each message");
  }
  EXPECT_TRUE(fs::is_empty(tmp));
  // An MCAP bag compressed file by file: its odometry, bit for bit.
  const std::string mcap_folder = dir + "/turtlebot";
  fs::create_directories(mcap_folder);
  fs::copy_file(SourcePath(kMcap), mcap_folder + "/turtlebot_0.mcap");
  std::ofstream(mcap_folder + "/metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n"
         "  relative_file_paths:\n  - turtlebot_0.mcap\n  compression_format: ''\n"
         "  compression_mode: ''\n";
  const std::string mcap_by_file = compress(mcap_folder, "file", "turtlebot_by_file");
  const Trajectory odometry = Read(SourcePath(kMcap), "/odom");
  ExpectSame(Read(mcap_by_file, "/odom"), odometry, true, 0.0);
  EXPECT_TRUE(fs::is_empty(tmp));
  // And message by message (in a zstd chunk, or in an uncompressed one).
  for (const char* layout : {"zstd", "none"}) {
    SCOPED_TRACE(layout);
    const std::string path = dir + "/messages.mcap";
    ASSERT_EQ(test::RunPython("recompress_mcap.py", "'" + SourcePath(kMcap) + "' '" + path + "' " +
                                                        std::string(layout) + " --zstd-messages"),
              0);
    ExpectSame(Read(path, "/odom"), odometry, true, 0.0);
    EXPECT_EQ(InfoValue(path, "compression"), "zstd, each message");
  }

  // A compressed file cut short, and a message whose frame is cut short.
  const std::string cut = dir + "/cut.db3.zstd";
  const std::string zstd_file = by_file + "/tf_example.db3.zstd";
  WritePrefix(zstd_file, cut, fs::file_size(zstd_file) / 2);
  ExpectError(cut, tf, "cut short (its zstd data end inside a frame)");
  EXPECT_TRUE(fs::is_empty(tmp));
  // zstd data that expand far more than a bag does (64 MiB of zeros in 2
  // KiB) are not decompressed to the end.
  const std::string zeros(64 << 20, '\0');
  std::string bomb(ZSTD_compressBound(zeros.size()), '\0');
  bomb.resize(ZSTD_compress(bomb.data(), bomb.size(), zeros.data(), zeros.size(), 3));
  ASSERT_LT(bomb.size(), 16384u);
  std::ofstream(dir + "/zeros.db3.zstd", std::ios::binary) << bomb;
  ExpectError(dir + "/zeros.db3.zstd", tf, "decompresses to more than");
  EXPECT_TRUE(fs::is_empty(tmp));
  const std::string cut_message = compress(SourcePath(kTfFolder), "message", "cut_message");
  ExecuteSql(cut_message + "/tf_example.db3",
             "UPDATE messages SET data = substr(data, 1, length(data) - 4) WHERE id = 10");
  ExpectError(cut_message, tf, "tf_example.db3: /tf message 9: cut short");
  // metadata.yaml's compression fields.
  const std::string lz4 = compress(SourcePath(kTfFolder), "file", "lz4");
  ReplaceInFile(lz4 + "/metadata.yaml", "compression_format: zstd", "compression_format: lz4");
  ExpectError(lz4, tf, "metadata.yaml: compression_format 'lz4' is not supported");
  ReplaceInFile(lz4 + "/metadata.yaml", "compression_mode: FILE", "compression_mode: whole");
  ExpectError(lz4, tf, "metadata.yaml: compression_mode 'whole' is none of NONE, FILE and MESSAGE");
  // No temporary file without TMPDIR's folder: an error naming it.
  setenv("TMPDIR", (dir + "/nowhere").c_str(), 1);
  ExpectError(by_file, tf,
              "tf_example.db3.zstd: cannot create a temporary file for its decompressed copy in '" +
                  dir + "/nowhere' (TMPDIR sets where it is written)");
  unsetenv("TMPDIR");
}

// A bag in WAL journal mode (rosbag2's "resilient" preset): read without
// leaving -wal and -shm files beside it, and with the messages a -wal file
// left by a recorder that died still holds.
TEST(Ros2Bag, WalModeBagsAreReadWithoutLeavingFilesAndWithTheirWal) {
  const std::string dir = ScratchDir("ros2_wal");
  const std::string closed = dir + "/closed/tf.db3", unclosed = dir + "/unclosed/tf.db3";
  fs::create_directories(dir + "/closed");
  fs::create_directories(dir + "/unclosed");
  const std::string db3 = SourcePath(kTfFolder + "/tf_example.db3");
  ASSERT_EQ(test::RunPython("wal_bag.py", "'" + db3 + "' '" + closed + "'"), 0);
  ASSERT_EQ(test::RunPython("wal_bag.py", "'" + db3 + "' '" + unclosed + "' 10"), 0);
  ASSERT_TRUE(fs::exists(unclosed + "-wal"));
  const auto count = [](const std::string& path) {
    for (const LogTopicInfo& t : ReadLogInfo(path).topics) {
      if (t.name == "/tf") return t.count;
    }
    return int64_t{-1};
  };
  EXPECT_EQ(count(closed), 517);
  EXPECT_EQ(Read(closed, "/tf:odom.base_link").size(), 517u);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir + "/closed")) ++files;
  EXPECT_EQ(files, 1);  // tf.db3 alone.
  EXPECT_EQ(count(unclosed), 527);
}

// PX4's odometry over its ROS 2 bridge: the shipped ULog's
// vehicle_local_position (with vehicle_attitude) as px4_msgs VehicleOdometry
// messages in a ROS 2 bag (tests/data/write_px4_odometry_bag.py, its own CDR
// encoder), read as the ULog itself is: PX4's stamps and frames converted to
// ENU, or kept with frame "ned". The estimator resets twice (its
// reset_counter 254 -> 255 at the sample after the unset one, which carries
// the new count, and 255 -> 0 at sample 200): both are reported, at the
// first kept sample with the new count.
TEST(Ros2Bag, Px4VehicleOdometryReadsAsTheSameFlightsUlog) {
  const std::string dir = ScratchDir("ros2_px4");
  const std::string ulog = SourcePath("tests/data/logs/px4_sample.ulg");
  TrajectoryReadOptions ned;
  ned.derive_missing = false;
  ned.frame = "ned";
  ned.keep_invalid_estimates = true;  // The ULog's x, y are marked invalid (ulog_test.cc).
  const Trajectory raw = ReadTrajectory(ulog, ned);
  ASSERT_GT(raw.size(), 600u);
  ASSERT_TRUE(raw.has_velocity);
  WriteTrajectory(dir + "/samples.csv", raw, "csv", false);
  TrajectoryReadOptions as_logged;
  as_logged.derive_missing = false;
  as_logged.keep_invalid_estimates = true;
  const Trajectory enu = ReadTrajectory(ulog, as_logged);
  for (const char* velocity_frame : {"ned", "body"}) {
    SCOPED_TRACE(velocity_frame);
    const std::string bag = dir + "/" + velocity_frame + ".db3";
    ASSERT_EQ(
        test::RunPython("write_px4_odometry_bag.py",
                        "'" + dir + "/samples.csv' '" + bag + "' " + velocity_frame + " 11 11,200"),
        0);
    for (const bool keep_ned : {false, true}) {
      SCOPED_TRACE(keep_ned ? "ned" : "enu");
      TrajectoryReadOptions options = keep_ned ? ned : as_logged;
      TrajectoryReadSummary summary;
      const Trajectory read = ReadTrajectory(bag, options, &summary);
      EXPECT_EQ(summary.topic, "/fmu/out/vehicle_odometry");
      EXPECT_EQ(summary.message_type, "px4_msgs/VehicleOdometry");
      EXPECT_EQ(summary.frame, keep_ned ? "ned" : "enu");
      EXPECT_EQ(summary.unset_samples, 1);
      EXPECT_EQ(read.velocity_source, "logged");
      const Trajectory& expected = keep_ned ? raw : enu;
      ASSERT_EQ(summary.estimator_resets.size(), 2u);
      for (int k = 0; k < 2; ++k) {
        const EstimatorReset& r = summary.estimator_resets[k];
        EXPECT_EQ(r.t_s, expected.samples[k == 0 ? 11 : 200].t_s) << k;
        EXPECT_EQ(r.axes, "any");
        EXPECT_TRUE(r.delta_m.array().isNaN().all()) << r.delta_m.transpose();
      }
      ASSERT_EQ(read.size(), expected.size());
      for (size_t i = 0; i < read.size(); ++i) {
        const TrajectorySample &a = read.samples[i], &b = expected.samples[i];
        ASSERT_EQ(a.t_s, b.t_s) << i;  // PX4's clock, not the bag's.
        ASSERT_LT((a.position_m - b.position_m).norm(), 1e-5 * (1 + b.position_m.norm())) << i;
        ASSERT_LT(a.orientation.angularDistance(b.orientation), 1e-6) << i;
        ASSERT_LT((a.velocity_mps - b.velocity_mps).norm(), 1e-5 * (1 + b.velocity_mps.norm()))
            << i;
      }
    }
  }
  // Other topics are in the frames they were recorded in.
  TrajectoryReadOptions mcap_ned = ned;
  mcap_ned.topic = "/odom";
  try {
    ReadTrajectory(SourcePath(kMcap), mcap_ned);
    FAIL() << "frame ned on nav_msgs/Odometry";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--frame applies to PX4's logs"), std::string::npos)
        << e.what();
  }
  // The layout of an older PX4 (larger): bad rows naming it.
  const std::string old_layout = dir + "/ned.db3";
  ExecuteSql(old_layout, "UPDATE messages SET data = data || zeroblob(64) WHERE id = 5");
  ExpectError(old_layout, "", "the message of an older PX4");
}

// The bytes of data memory this process uses (VmData: its heap and private
// writable mappings, which RLIMIT_DATA limits; not files mapped read-only).
size_t DataMemoryBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmData:", 0) == 0) return std::stoull(line.substr(7)) << 10;  // kB.
  }
  return 0;
}

// Whether `run` returns, without throwing, in a child process whose data
// memory may grow by at most `headroom_bytes` (an allocation beyond is
// std::bad_alloc).
bool RunsWithinDataMemory(size_t headroom_bytes, const std::function<void()>& run) {
  const pid_t pid = fork();
  if (pid == 0) {
    const rlim_t limit = DataMemoryBytes() + headroom_bytes;
    const rlimit data{limit, limit};
    if (setrlimit(RLIMIT_DATA, &data) != 0) _exit(2);
    try {
      run();
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// Recordings hold more than poses: here 96 MB of a camera's images on
// /camera/image_raw (tests/data/add_bulk_topic.py), in MCAP chunks shared
// with the other topics (as rosbag2 writes them) or of their own, and 8 MB
// in a sqlite3 bag. Their poses read as from the bags without them. An MCAP
// file is mapped, not copied into memory (it was: 1.3 GB of memory to read a
// 630 MB file), and chunks of the camera alone are not read when a pose
// topic is: one damaged there does not matter, while log info, which reads
// every chunk, finds it.
TEST(Ros2Bag, BagsWithACameraTopicReadTheirPosesAsWithout) {
  const std::string dir = ScratchDir("ros2_bulky");
  const std::string mixed = dir + "/mixed.mcap", split = dir + "/split.mcap";
  const std::string db3 = dir + "/tf.db3";
  ASSERT_EQ(test::RunPython("add_bulk_topic.py", "'" + SourcePath(kMcap) + "' " + mixed + " 96"),
            0);
  ASSERT_EQ(test::RunPython("add_bulk_topic.py",
                            "'" + SourcePath(kMcap) + "' " + split + " 8 --chunk-per-topic"),
            0);
  ASSERT_EQ(test::RunPython("add_bulk_topic.py",
                            "'" + SourcePath(kTfFolder + "/tf_example.db3") + "' " + db3 + " 8"),
            0);
  const auto count = [](const std::string& path, const std::string& topic) {
    for (const LogTopicInfo& t : ReadLogInfo(path).topics) {
      if (t.name == topic) return t.count;
    }
    return int64_t{-1};
  };
  const Trajectory odom = Read(SourcePath(kMcap), "/odom");
  for (const std::string& path : {mixed, split}) {
    SCOPED_TRACE(path);
    ExpectSame(Read(path, "/odom"), odom, true, 0.0);
    EXPECT_EQ(count(path, "/odom"), 2639);
  }
  EXPECT_EQ(count(mixed, "/camera/image_raw"), 384);  // 96 MB of 256 KB images.
  EXPECT_EQ(count(split, "/camera/image_raw"), 32);
  ExpectSame(Read(split, "/odom"), Reference(split, "/odom", "odometry", dir), true, 1e-9);
  ExpectSame(Read(db3, "/tf:odom.base_link"),
             Read(SourcePath(kTfFolder + "/tf_example.db3"), "/tf:odom.base_link"), false, 0.0);
  EXPECT_EQ(count(db3, "/camera/image_raw"), 32);
  EXPECT_EQ(count(db3, "/tf"), 517);

#if defined(__SANITIZE_ADDRESS__)
  std::cerr << "the memory limit is not checked under AddressSanitizer (its shadow memory)\n";
#else
  constexpr size_t kHeadroom = size_t{32} << 20;
  // The limit holds: the file's bytes do not fit under it.
  EXPECT_FALSE(RunsWithinDataMemory(kHeadroom, [&] {
    const std::string bytes(fs::file_size(mixed), '\0');
    if (bytes.empty()) throw Error("empty");
  }));
  EXPECT_TRUE(RunsWithinDataMemory(kHeadroom, [&] {
    if (Read(mixed, "/odom").size() != 2639) throw Error("not the odometry");
  }));
  EXPECT_TRUE(RunsWithinDataMemory(kHeadroom, [&] { ReadLogInfo(mixed); }));
#endif

  // One pixel damaged in a chunk of images alone: its CRC no longer matches.
  std::string bytes = test::Slurp(split);
  const size_t image = bytes.find(std::string("\x07\0\0\0camera\0", 11));
  ASSERT_NE(image, std::string::npos);
  bytes[image + 1000] = static_cast<char>(bytes[image + 1000] ^ 1);
  const std::string damaged = dir + "/damaged.mcap";
  std::ofstream(damaged, std::ios::binary) << bytes;
  ExpectSame(Read(damaged, "/odom"), odom, true, 0.0);
  EXPECT_THROW(ReadLogInfo(damaged), Error);
}

// MCAP files converted from ROS1 bags (`mcap convert`, Foxglove): ros1
// messages, as rospy serialized them (tests/data/bag_to_mcap.py copies a
// bag's raw messages into MCAP), read as Debian's rosbag_storage reads the
// bag itself: poses with the velocity of their TwistStamped topic,
// odometry with its twist, and TF chains. Other encodings are refused by
// name.
TEST(Ros2Bag, McapConvertedFromRos1BagsReadsAsTheBags) {
  const std::string dir = ScratchDir("ros2_ros1_mcap");
  const std::string written = dir + "/written.bag";
  ASSERT_EQ(test::RunPython("write_test_bag.py", "'" + written + "'"), 0);
  struct Case {
    std::string bag, topic;
    bool velocity;
  };
  for (const Case& c :
       {Case{SourcePath("datasets/logs/rotors_waypoint_example.bag"), "/ground_truth/pose", true},
        Case{written, "/vicon/odom", true}, Case{written, "/uav/pose", true},
        Case{SourcePath(kTfBag), "/tf:odom.base_link", false}}) {
    SCOPED_TRACE(c.bag + " " + c.topic);
    const std::string mcap = dir + "/" + fs::path(c.bag).stem().string() + ".mcap";
    ASSERT_EQ(test::RunPython("bag_to_mcap.py", "'" + c.bag + "' '" + mcap + "'"), 0);
    TrajectoryReadSummary from_bag, from_mcap;
    const Trajectory bag = Read(c.bag, c.topic, &from_bag);
    const Trajectory converted = Read(mcap, c.topic, &from_mcap);
    EXPECT_EQ(from_mcap.format, "mcap");
    EXPECT_EQ(from_mcap.message_type, from_bag.message_type);
    EXPECT_EQ(from_mcap.velocity_topic, from_bag.velocity_topic);
    EXPECT_EQ(converted.has_velocity, c.velocity);
    ExpectSame(converted, bag, c.velocity, 0.0);
    std::map<std::string, std::string> info;
    for (const auto& [key, value] : ReadLogInfo(mcap).info) info[key] = value;
    EXPECT_EQ(info["message encodings other than cdr"], "ros1");
  }
  // A PoseStamped's twist topic is that of its namespace.
  TrajectoryReadSummary summary;
  Read(dir + "/written.mcap", "/uav/pose", &summary);
  EXPECT_EQ(summary.velocity_topic, "/uav/twist");
  // The same channels said to be JSON (Foxglove's other encodings).
  std::string bytes = test::Slurp(dir + "/written.mcap");
  const std::string ros1("\x04\0\0\0ros1", 8), json("\x04\0\0\0json", 8);
  for (size_t at = bytes.find(ros1); at != std::string::npos; at = bytes.find(ros1, at)) {
    bytes.replace(at, ros1.size(), json);
  }
  std::ofstream(dir + "/json.mcap", std::ios::binary) << bytes;
  ExpectError(dir + "/json.mcap", "/vicon/odom",
              "json.mcap: the messages of /vicon/odom are encoded 'json'; eva reads cdr (ROS 2) "
              "and ros1 (a bag converted to MCAP)");
}

// geometry_msgs/msg/TwistStamped (and PointStamped) in CDR, encoded by
// hand: stamp 12.5 s,
// frame_id "map", linear (1, -2, 3), angular (0, 0, 0.5); the doubles start
// at offset 16 from the header, aligned.
TEST(Ros2Bag, CdrTwistAndPointStampedDecode) {
  std::string m("\0\1\0\0", 4);
  const auto put = [&m](const void* p, size_t n) { m.append(static_cast<const char*>(p), n); };
  const int32_t sec = 12;
  const uint32_t nanosec = 500000000, length = 4;
  put(&sec, 4);
  put(&nanosec, 4);
  put(&length, 4);
  m += std::string("map\0", 4);
  for (const double v : {1.0, -2.0, 3.0, 0.0, 0.0, 0.5}) put(&v, 8);
  const internal::StampedVelocity v = internal::DecodeCdrTwist(m, "test");
  EXPECT_EQ(v.stamp_s, 12.5);
  EXPECT_EQ(v.velocity_mps, Eigen::Vector3d(1, -2, 3));
  // A PointStamped is laid out as the start of it.
  const internal::PoseMessage point =
      internal::DecodeCdrPose(m, "geometry_msgs/PointStamped", "test");
  EXPECT_EQ(point.stamp_s, 12.5);
  EXPECT_EQ(point.frame_id, "map");
  EXPECT_EQ(point.position_m, Eigen::Vector3d(1, -2, 3));
  EXPECT_THROW(internal::DecodeCdrTwist(m.substr(0, m.size() - 8), "test"), Error);
}

TEST(Ros2Bag, CdrMessagesShorterThanTheirTypeAreErrors) {
  // A real odometry message, as eva encodes it, cut at every length.
  internal::StampedPose pose;
  pose.stamp_s = 12.5;
  pose.position_m = {1, 2, 3};
  const std::string message =
      internal::EncodeCdrOdometry(pose, Eigen::Vector3d(0.5, 0, 0), "map", "base_link");
  const internal::PoseMessage decoded =
      internal::DecodeCdrPose(message, "nav_msgs/Odometry", "test");
  EXPECT_EQ(decoded.stamp_s, 12.5);
  EXPECT_EQ(decoded.child_frame_id, "base_link");
  EXPECT_EQ(decoded.position_m, pose.position_m);
  EXPECT_EQ(decoded.velocity_mps, Eigen::Vector3d(0.5, 0, 0));
  for (size_t n = 0; n < message.size(); ++n) {
    EXPECT_THROW(internal::DecodeCdrPose(message.substr(0, n), "nav_msgs/Odometry", "test"), Error)
        << n;
  }
  std::string big_endian = message;
  big_endian[1] = 0;
  EXPECT_THROW(internal::DecodeCdrPose(big_endian, "nav_msgs/Odometry", "test"), Error);
}

}  // namespace
}  // namespace eva
