// `eva log` and the new formats from the command line: info against
// pyulog's own output, conversions that round-trip byte for byte, Debian's
// python3 rosbag reading eva's ROS1 bag, and compare and replan on ULog logs.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "corrupt_logs.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

using test::RunEva;
using test::SourcePath;

const std::string kUlog = "tests/data/logs/px4_sample.ulg";

TEST(CliLogTest, InfoOfAPx4LogPrintsWhatPyulogPrints) {
  const std::string dir = test::ScratchDir("cli_log_info");
  const auto r = RunEva(dir, "log info '" + SourcePath(kUlog) + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // ulog_info's output, then ulog_messages' under a heading.
  EXPECT_EQ(r.out, test::Slurp(SourcePath("tests/data/logs/px4_sample_info.txt")) +
                       "\nLogged messages:\n" +
                       test::Slurp(SourcePath("tests/data/logs/px4_sample_messages.txt")));
  const auto j = RunEva(dir, "log info '" + SourcePath(kUlog) + "' --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto info = nlohmann::json::parse(j.out);
  EXPECT_EQ(info["format"], "ulog");
  EXPECT_EQ(info["dropouts"]["count"], 4);
  EXPECT_EQ(info["info"]["ver_hw"], "AUAV_X21");
}

TEST(CliLogTest, InfoOfABagListsTopicsAndTfTransforms) {
  const std::string dir = test::ScratchDir("cli_log_info_bag");
  const auto r = RunEva(
      dir, "log info '" + SourcePath("tests/data/logs/evo_nav2_turtlebot.mcap") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "mcap");
  std::map<std::string, int64_t> counts;
  for (const auto& t : j["topics"]) counts[t["name"]] = t["count"];
  EXPECT_EQ(counts["/odom"], 2639);
  EXPECT_EQ(counts["/amcl_pose"], 135);
  std::set<std::string> chains;
  for (const auto& e : j["tf"]) chains.insert(e["topic"]);
  EXPECT_TRUE(chains.count("/tf:odom.base_link"));
  EXPECT_TRUE(chains.count("/tf:map.odom"));
  const auto text =
      RunEva(dir, "log info '" + SourcePath("tests/data/logs/evo_tf_example.bag") + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(std::regex_search(text.out, std::regex("\nodom +base_footprint +517\n"))) << text.out;
  const auto formats = RunEva(dir, "log formats");
  for (const char* f : {"ulog (.ulg)", "mcap (.mcap)", "bag2 (.db3 .zstd or a folder)"}) {
    EXPECT_NE(formats.out.find(f), std::string::npos) << formats.out;
  }
}

// RotorS' topic names run past any fixed width: every row's type starts in
// the header's "type" column.
TEST(CliLogTest, InfoTableColumnsHoldTheLongestTopic) {
  const std::string dir = test::ScratchDir("cli_log_info_widths");
  const auto r =
      RunEva(dir, "log info '" + SourcePath("datasets/logs/rotors_waypoint_example.bag") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  size_t type_column = std::string::npos;
  int rows = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("topic ", 0) == 0) type_column = line.find(" type ") + 1;
    if (line.rfind("/", 0) != 0 || type_column == std::string::npos) continue;
    ++rows;
    ASSERT_GT(line.size(), type_column) << line;
    EXPECT_EQ(line[type_column - 1], ' ') << line;
    EXPECT_NE(line[type_column], ' ') << line;
  }
  EXPECT_EQ(rows, 5) << r.out;
  EXPECT_NE(r.out.find("/asymmetric_quadrotor/command/trajectory_position_yaw "),
            std::string::npos);
}

// Recordings cut short: an MCAP file cut in its chunk, a ROS1 bag never
// closed. `log info` reads what they hold and says so; reading a trajectory
// from one is an error that points at --skip-bad-rows, which reads the
// messages before the cut.
TEST(CliLogTest, RecordingsCutShortReadUpToTheCutWithSkipBadRows) {
  const std::string dir = test::ScratchDir("cli_log_cut");
  const std::string mcap = test::Slurp(SourcePath("tests/data/logs/evo_nav2_turtlebot.mcap"));
  std::ofstream(dir + "/cut.mcap", std::ios::binary) << mcap.substr(0, 180000);
  ASSERT_EQ(test::RunPython("unclosed_bag.py", "'" + dir + "/unclosed.bag' lz4"), 0);
  struct Case {
    std::string file, topic, said;
  };
  for (const Case& c : {Case{"cut.mcap", "/odom", "cut short in the chunk at byte 58"},
                        Case{"unclosed.bag", "/odom", "no index"}}) {
    SCOPED_TRACE(c.file);
    const auto info = RunEva(dir, "log info " + c.file);
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("\ntruncated: " + c.said), std::string::npos) << info.out;
    const auto json = RunEva(dir, "log info " + c.file + " --json");
    ASSERT_EQ(json.exit_code, 0) << json.err;
    const std::string truncated = nlohmann::json::parse(json.out)["info"]["truncated"];
    EXPECT_EQ(truncated.rfind(c.said, 0), 0u) << truncated;
    const std::string convert = "log convert " + c.file + " " + c.file + ".tum --topic " + c.topic;
    const auto refused = RunEva(dir, convert);
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_NE(refused.err.find(c.file), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("--skip-bad-rows"), std::string::npos) << refused.err;
    const auto read = RunEva(dir, convert + " --skip-bad-rows");
    ASSERT_EQ(read.exit_code, 0) << read.err;
    EXPECT_NE(read.err.find(": 1 bad row skipped (" + c.file + ":message "), std::string::npos)
        << read.err;
    EXPECT_GT(ReadTrajectory(dir + "/" + c.file + ".tum").size(), 150u);
  }
}

TEST(CliLogTest, BagsRosbag2CompressedConvertAsTheOriginal) {
  const std::string dir = test::ScratchDir("cli_log_zstd");
  const std::string folder = SourcePath("tests/data/logs/evo_tf_example");
  const std::string tf = " --topic /tf:odom.base_link";
  ASSERT_EQ(RunEva(dir, "log convert '" + folder + "' plain.tum" + tf).exit_code, 0);
  for (const std::string mode : {"file", "message"}) {
    SCOPED_TRACE(mode);
    ASSERT_EQ(test::RunPython("compress_ros2_bag.py",
                              "'" + folder + "' '" + dir + "/" + mode + "' " + mode),
              0);
    const auto json = RunEva(dir, "log info " + mode + " --json");
    ASSERT_EQ(json.exit_code, 0) << json.err;
    const std::string compression = nlohmann::json::parse(json.out)["info"]["compression"];
    EXPECT_EQ(compression.rfind("zstd, each " + mode, 0), 0u) << compression;
    const auto convert = RunEva(dir, "log convert " + mode + " " + mode + ".tum" + tf);
    ASSERT_EQ(convert.exit_code, 0) << convert.err;
    EXPECT_EQ(test::Slurp(dir + "/" + mode + ".tum"), test::Slurp(dir + "/plain.tum"));
  }
  // A format rosbag2 does not write: exit 2, naming the field.
  std::string metadata = test::Slurp(dir + "/file/metadata.yaml");
  metadata.replace(metadata.find("compression_format: zstd"), 24, "compression_format: bz2");
  std::ofstream(dir + "/file/metadata.yaml") << metadata;
  const auto refused = RunEva(dir, "log convert file refused.tum" + tf);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("metadata.yaml: compression_format 'bz2' is not supported"),
            std::string::npos)
      << refused.err;
}

TEST(CliLogTest, ConversionsRoundTripByteForByte) {
  const std::string dir = test::ScratchDir("cli_log_convert");
  // A flight eva flew, as TUM.
  ASSERT_EQ(
      RunEva(dir, "log convert '" + SourcePath("datasets/flights/forest-0.16-seed1/flight.csv") +
                      "' flight.tum")
          .exit_code,
      0);
  // TUM -> MCAP -> TUM and TUM -> ROS1 bag -> TUM.
  for (const std::string via : {"mcap", "bag"}) {
    SCOPED_TRACE(via);
    const auto a = RunEva(dir, "log convert flight.tum flight." + via);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto b = RunEva(dir, "log convert flight." + via + " back_" + via + ".tum");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(test::Slurp(dir + "/back_" + via + ".tum"), test::Slurp(dir + "/flight.tum"));
  }
  // Debian's python3 rosbag reads the bag eva wrote.
  const Trajectory tum = ReadTrajectory(dir + "/flight.tum");
  const std::string script =
      "import rosbag; m = [x.message for x in rosbag.Bag('" + dir +
      "/flight.bag').read_messages(topics=['/eva/odometry'])]; print(len(m), "
      "m[7].header.stamp.to_sec(), m[7].pose.pose.position.x)";
  FILE* p = popen(("/usr/bin/python3 -c \"" + script + "\"").c_str(), "r");
  ASSERT_NE(p, nullptr);
  size_t count = 0;
  double t = 0, x = 0;
  ASSERT_EQ(fscanf(p, "%zu %lf %lf", &count, &t, &x), 3);
  pclose(p);
  EXPECT_EQ(count, tum.size());
  EXPECT_NEAR(t, tum.samples[7].t_s, 1e-9);
  EXPECT_NEAR(x, tum.samples[7].position_m.x(), 1e-9);
  // Not overwritten without --force; an unwritable format is a clear error.
  const auto again = RunEva(dir, "log convert flight.tum flight.mcap");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("flight.mcap: already exists"), std::string::npos) << again.err;
  EXPECT_EQ(RunEva(dir, "log convert flight.tum flight.mcap --force").exit_code, 0);
  const auto ulog = RunEva(dir, "log convert flight.tum out.ulg");
  EXPECT_EQ(ulog.exit_code, 2);
  EXPECT_NE(ulog.err.find("cannot tell the log format to write"), std::string::npos) << ulog.err;
}

// A motion-capture export as ground truth: a rigid body of OptiTrack
// Motive's CSV (the frames it was not tracked in left out) compared with
// its own conversion.
TEST(CliLogTest, CompareReadsARigidBodyOfAMotiveExport) {
  const std::string dir = test::ScratchDir("cli_log_motive");
  const std::string motive = "'" + SourcePath("tests/data/logs/motive_pathviewr_example.csv") + "'";
  const auto convert = RunEva(dir, "log convert " + motive + " gt.tum --topic device03");
  ASSERT_EQ(convert.exit_code, 0) << convert.err;
  EXPECT_NE(convert.err.find("2 samples of 'device03' have no position"), std::string::npos)
      << convert.err;
  const auto c = RunEva(dir, "compare " + motive + " gt.tum --ref-topic device03 --out c --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["ref"]["format"], "motive");
  EXPECT_EQ(j["ref"]["topic"], "device03");
  EXPECT_EQ(j["ref"]["frame"], "enu");
  EXPECT_EQ(j["ref"]["unset_samples"], 2);
  EXPECT_EQ(j["association"]["matched"], 932);
  EXPECT_LT(j["position_error_m"]["max"].get<double>(), 1e-8);
  const auto several = RunEva(dir, "compare " + motive + " gt.tum --out s");
  EXPECT_EQ(several.exit_code, 2);
  EXPECT_NE(several.err.find("3 rigid bodies (device02, device03, device05): name one with "
                             "--topic"),
            std::string::npos)
      << several.err;
  const auto info = RunEva(dir, "log info " + motive);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(std::regex_search(info.out, std::regex("\ndevice05 +Rigid Body +748 "))) << info.out;
  // Replanned in a map it was not recorded in, where its route's end lies
  // in an obstacle's clearance: the re-flight fails before its first step,
  // which is a verdict, not a crash (it was a segmentation fault).
  const auto replan = RunEva(dir, "replan --map '" + SourcePath("maps/kr_indoor_lab.pcd") +
                                      "' --log " + motive + " --topic device05 --out replan");
  EXPECT_EQ(replan.exit_code, 1) << replan.err;
  EXPECT_NE(replan.err.find("the re-flight: no reference could be planned"), std::string::npos)
      << replan.err;
  const auto rj = nlohmann::json::parse(test::Slurp(dir + "/replan/replan.json"));
  EXPECT_EQ(rj["closed_loop"]["ape_m"]["error"], "the re-flight has no samples");
  EXPECT_EQ(rj["closed_loop"]["outcome"], "failure");
}

TEST(CliLogTest, CompareAndReplanReadPx4Logs) {
  const std::string dir = test::ScratchDir("cli_log_ulog");
  // The real log's local position: 678 samples, in ENU, whose x and y PX4
  // marked invalid (no horizontal fix): left out, so nothing is left to read,
  // unless asked for.
  const auto refused = RunEva(
      dir, "compare '" + SourcePath(kUlog) + "' '" + SourcePath(kUlog) + "' --out same --json");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("px4_sample.ulg: 'vehicle_local_position:0' has 0 samples with a "
                             "valid position: PX4 marked 678 of its 678 estimates invalid"),
            std::string::npos)
      << refused.err;
  const auto c = RunEva(dir, "compare '" + SourcePath(kUlog) + "' '" + SourcePath(kUlog) +
                                 "' --keep-invalid --out same --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["ref"]["samples"], 678);
  EXPECT_EQ(j["ref"]["frame"], "enu");
  EXPECT_EQ(j["ref"]["topic"], "vehicle_local_position:0");
  EXPECT_EQ(j["association"]["matched"], 678);
  // It was recorded on the bench: replan reads it and says it does not move.
  const auto bench =
      RunEva(dir, "replan --map '" + SourcePath("maps/kr_indoor_lab.pcd") + "' --log '" +
                      SourcePath(kUlog) + "' --keep-invalid --out bench");
  EXPECT_EQ(bench.exit_code, 2);
  EXPECT_NE(bench.err.find("needs a log that moves"), std::string::npos) << bench.err;
  EXPECT_NE(bench.err.find("678 given"), std::string::npos) << bench.err;

  // The same local position as PX4's ROS 2 bridge publishes it
  // (px4_msgs/VehicleOdometry in a ROS 2 bag, the velocity in the body
  // frame, the estimator reset at sample 300): compared with the ULog, the
  // same flight, and the reset reported.
  ASSERT_EQ(
      RunEva(dir, "log convert '" + SourcePath(kUlog) + "' ned.csv --frame ned --keep-invalid")
          .exit_code,
      0);
  ASSERT_EQ(test::RunPython("write_px4_odometry_bag.py",
                            "'" + dir + "/ned.csv' '" + dir + "/px4.db3' body -1 300"),
            0);
  const auto info = RunEva(dir, "log info px4.db3");
  EXPECT_TRUE(std::regex_search(
      info.out, std::regex("\n/fmu/out/vehicle_odometry +px4_msgs/VehicleOdometry +678 ")))
      << info.out;
  const auto bridge = RunEva(dir, "compare '" + SourcePath(kUlog) +
                                      "' px4.db3 --keep-invalid --align none --out bridge --json");
  ASSERT_EQ(bridge.exit_code, 0) << bridge.err;
  const auto b = nlohmann::json::parse(bridge.out);
  EXPECT_EQ(b["est"]["topic"], "/fmu/out/vehicle_odometry");
  EXPECT_EQ(b["est"]["frame"], "enu");
  EXPECT_EQ(b["association"]["matched"], 678);
  EXPECT_LT(b["position_error_m"]["max"].get<double>(), 1e-5);
  EXPECT_LT(b["speed_error_mps"]["max"].get<double>(), 1e-5);
  ASSERT_EQ(b["est"]["estimator_resets"].size(), 1u) << b["est"];
  const auto& reset = b["est"]["estimator_resets"][0];
  EXPECT_EQ(reset["axes"], "any");
  EXPECT_EQ(reset["delta_m"], nlohmann::json::parse("[null, null, null]")) << reset;
  EXPECT_TRUE(b["ref"]["estimator_resets"].empty()) << b["ref"];
  std::smatch at;
  ASSERT_TRUE(std::regex_search(
      bridge.err, at,
      std::regex("px4.db3: PX4's estimator reset 1 time in '/fmu/out/vehicle_odometry' \\(any at "
                 "([0-9.]+) s, its jump not logged\\)")))
      << bridge.err;
  EXPECT_NEAR(std::stod(at[1]), reset["t_s"].get<double>(), 1e-3);

  // A flight written from the format (tests/data/write_test_ulog.py): the
  // setpoints against what was flown (the writer makes them equal where set).
  ASSERT_EQ(std::system(("/usr/bin/python3 '" + SourcePath("tests/data/write_test_ulog.py") +
                         "' '" + dir + "/flight.ulg' '" + dir + "/expected'")
                            .c_str()),
            0);
  const auto sp =
      RunEva(dir,
             "compare flight.ulg flight.ulg --ref-topic vehicle_local_position_setpoint "
             "--est-topic vehicle_local_position --out sp --json");
  ASSERT_EQ(sp.exit_code, 0) << sp.err;
  const auto s = nlohmann::json::parse(sp.out);
  EXPECT_EQ(s["ref"]["unset_samples"], 3);
  EXPECT_EQ(s["association"]["matched"], 22);
  EXPECT_LT(s["position_error_m"]["max"].get<double>(), 1e-6);
  EXPECT_NE(sp.err.find("have no position (PX4's NaN: not set"), std::string::npos) << sp.err;
  // Replanned on a map; --frame ned is refused for other formats.
  const auto replan = RunEva(dir, "replan --map '" + SourcePath("maps/kr_indoor_lab.pcd") +
                                      "' --log flight.ulg --every 10 --out replan");
  ASSERT_EQ(replan.exit_code, 0) << replan.err;
  const auto rj = nlohmann::json::parse(test::Slurp(dir + "/replan/replan.json"));
  // 51 local positions, 4 of them marked invalid by the estimator, and its
  // two resets (the writer's, in ENU) reported.
  EXPECT_EQ(rj["log"]["samples"], 47);
  EXPECT_EQ(rj["log"]["invalid_samples"], 4);
  EXPECT_EQ(rj["log"]["format"], "ulog");
  ASSERT_EQ(rj["log"]["estimator_resets"].size(), 2u);
  EXPECT_EQ(rj["log"]["estimator_resets"][0]["axes"], "xy");
  EXPECT_NEAR(rj["log"]["estimator_resets"][0]["t_s"].get<double>(), 4.02, 1e-9);
  EXPECT_NEAR(rj["log"]["estimator_resets"][0]["delta_m"][0].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(rj["log"]["estimator_resets"][0]["delta_m"][1].get<double>(), -0.3, 1e-6);
  EXPECT_EQ(rj["log"]["estimator_resets"][1]["axes"], "z");
  EXPECT_NEAR(rj["log"]["estimator_resets"][1]["delta_m"][2].get<double>(), 0.1, 1e-6);
  EXPECT_NE(replan.err.find("4 samples of 'vehicle_local_position:0' hold a position PX4's "
                            "estimator marked invalid"),
            std::string::npos)
      << replan.err;
  EXPECT_NE(replan.err.find("PX4's estimator reset 2 times in 'vehicle_local_position:0' (xy at "
                            "4.020 s by 0.361 m; z at 5.020 s by 0.100 m)"),
            std::string::npos)
      << replan.err;
  const auto ned =
      RunEva(dir, "compare '" + SourcePath("datasets/flights/forest-0.16-seed1/flight.csv") +
                      "' flight.ulg --frame ned --out ned");
  EXPECT_EQ(ned.exit_code, 2);
  EXPECT_NE(ned.err.find("--frame applies to PX4's logs (ULog files, px4_msgs topics of ROS 2 "
                         "bags: NED) and Motive exports (Y up); this is read as csv"),
            std::string::npos)
      << ned.err;
}

}  // namespace
}  // namespace eva
