// PX4 ULog files: the real log of pyulog's tests (tests/data/logs), checked
// against pyulog's own output for it, and a log written from the published
// format by tests/data/write_test_ulog.py with every feature the reader
// covers, checked against the values it wrote (converted to ENU there with
// rotation matrices, independently of eva).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

using test::ScratchDir;
using test::SourcePath;

const std::string kSample = "tests/data/logs/px4_sample.ulg";

// Runs the writer once for the suite.
class UlogTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ScratchDir("ulog");  // One folder per process (ScratchDir).
    const std::string command = "/usr/bin/python3 '" + SourcePath("tests/data/write_test_ulog.py") +
                                "' '" + dir_ + "/test.ulg' '" + dir_ + "/expected'";
    ASSERT_EQ(std::system(command.c_str()), 0);
    expected_ = nlohmann::json::parse(test::Slurp(dir_ + "/expected/expected.json"));
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string Written() { return dir_ + "/test.ulg"; }
  static Trajectory Expected(const std::string& name) {
    TrajectoryReadOptions csv;
    csv.derive_missing = false;
    return ReadTrajectory(dir_ + "/expected/" + name + ".csv", csv);
  }
  static std::string dir_;
  static nlohmann::json expected_;
};
std::string UlogTest::dir_;
nlohmann::json UlogTest::expected_;

void ExpectSameSamples(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(a.samples[i].t_s, b.samples[i].t_s, 1e-9);
    EXPECT_LT((a.samples[i].position_m - b.samples[i].position_m).norm(), 1e-6);
    EXPECT_LT((a.samples[i].velocity_mps - b.samples[i].velocity_mps).norm(), 1e-6);
    EXPECT_LT(a.samples[i].orientation.angularDistance(b.samples[i].orientation), 1e-6);
  }
}

// pyulog's ulog_info lines " name (multi_id, size)   count   bytes".
struct PyulogTopic {
  std::string name;
  int multi_id;
  int64_t size, count;
};

TEST_F(UlogTest, InfoOfTheRealLogIsWhatPyulogReports) {
  const LogInfo info = ReadLogInfo(SourcePath(kSample));
  EXPECT_EQ(info.format, "ulog");
  const std::string pyulog = test::Slurp(SourcePath("tests/data/logs/px4_sample_info.txt"));
  const std::regex topic_line(R"(^ (\S+) \((\d+), (\d+)\)\s+(\d+)\s+(\d+)$)");
  const std::regex info_line(R"(^ (\w+): (.*)$)");
  std::vector<PyulogTopic> topics;
  std::map<std::string, std::string> infos;
  std::istringstream lines(pyulog);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, topic_line)) {
      topics.push_back({m[1], std::stoi(m[2]), std::stoll(m[3]), std::stoll(m[4])});
    } else if (std::regex_match(line, m, info_line)) {
      infos[m[1]] = m[2];
    }
  }
  ASSERT_EQ(topics.size(), 15u);
  ASSERT_EQ(infos.size(), 4u);
  std::vector<PyulogTopic> ours;
  for (const LogTopicInfo& t : info.topics) {
    ours.push_back({t.name, t.multi_id, t.message_size, t.count});
  }
  ASSERT_EQ(ours.size(), topics.size());
  for (size_t i = 0; i < topics.size(); ++i) {
    SCOPED_TRACE(topics[i].name);
    EXPECT_EQ(ours[i].name, topics[i].name);
    EXPECT_EQ(ours[i].multi_id, topics[i].multi_id);
    EXPECT_EQ(ours[i].size, topics[i].size);
    EXPECT_EQ(ours[i].count, topics[i].count);
  }
  for (const auto& [key, value] : infos) {
    const auto it = std::find_if(info.info.begin(), info.info.end(),
                                 [&](const auto& kv) { return kv.first == key; });
    ASSERT_NE(it, info.info.end()) << key;
    EXPECT_EQ(it->second, value) << key;
  }
  // "Dropouts: count: 4, total duration: 0.1 s, max: 62 ms, mean: 29 ms".
  ASSERT_EQ(info.dropouts_ms.size(), 4u);
  EXPECT_EQ(*std::max_element(info.dropouts_ms.begin(), info.dropouts_ms.end()), 62);
  // pyulog's ulog_messages output, line for line.
  std::vector<std::string> messages;
  std::istringstream m(test::Slurp(SourcePath("tests/data/logs/px4_sample_messages.txt")));
  for (std::string line; std::getline(m, line);) messages.push_back(line);
  EXPECT_EQ(info.messages, messages);
}

// The real flight had no horizontal fix (no GPS, vision or flow): PX4 marked
// the horizontal position and velocity of all its 678 local positions
// invalid (xy_valid, v_xy_valid false; x = y = 0 throughout), the vertical
// ones valid. Read as it is, it would be a vertical line.
TEST_F(UlogTest, TheRealLogHasNoValidPositionUnlessInvalidEstimatesAreKept) {
  try {
    ReadTrajectory(SourcePath(kSample));
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("px4_sample.ulg: 'vehicle_local_position:0' has 0 samples with a valid "
                        "position: PX4 marked 678 of its 678 estimates invalid (xy_valid false "
                        "in 678, z_valid false in 0;"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("--keep-invalid"), std::string::npos) << what;
  }
  TrajectoryReadOptions options;
  options.keep_invalid_estimates = true;
  TrajectoryReadSummary summary;
  const Trajectory kept = ReadTrajectory(SourcePath(kSample), options, &summary);
  ASSERT_EQ(kept.size(), 678u);
  EXPECT_EQ(summary.invalid_samples, 0);
  EXPECT_TRUE(summary.estimator_resets.empty());
  EXPECT_EQ(kept.velocity_source, "logged");
  double horizontal = 0.0, vertical = 0.0;
  for (const TrajectorySample& s : kept.samples) {
    horizontal = std::max(horizontal, s.position_m.head<2>().norm());
    vertical = std::max(vertical, std::abs(s.position_m.z()));
  }
  EXPECT_EQ(horizontal, 0.0);
  EXPECT_GT(vertical, 0.05);
}

TEST_F(UlogTest, TheRealLogsLocalPositionInEnuAndNed) {
  TrajectoryReadSummary summary;
  TrajectoryReadOptions options;
  options.derive_missing = false;
  options.keep_invalid_estimates = true;  // Its x, y are invalid (above).
  const Trajectory enu = ReadTrajectory(SourcePath(kSample), options, &summary);
  EXPECT_EQ(summary.format, "ulog");
  EXPECT_EQ(summary.topic, "vehicle_local_position:0");
  EXPECT_EQ(summary.frame, "enu");
  ASSERT_EQ(enu.size(), 678u);
  EXPECT_TRUE(enu.has_velocity);
  EXPECT_TRUE(enu.has_orientation);  // From vehicle_attitude.
  options.frame = "ned";
  const Trajectory ned = ReadTrajectory(SourcePath(kSample), options, &summary);
  EXPECT_EQ(summary.frame, "ned");
  ASSERT_EQ(ned.size(), 678u);
  double worst_velocity = 0.0, worst_heading = 0.0;
  for (size_t i = 0; i < ned.size(); ++i) {
    const TrajectorySample &e = enu.samples[i], &n = ned.samples[i];
    EXPECT_EQ(e.t_s, n.t_s);
    // x_e = y_n, y_e = x_n, z_e = -z_n.
    EXPECT_NEAR(e.position_m.x(), n.position_m.y(), 1e-12);
    EXPECT_NEAR(e.position_m.y(), n.position_m.x(), 1e-12);
    EXPECT_NEAR(e.position_m.z(), -n.position_m.z(), 1e-12);
    EXPECT_NEAR(e.velocity_mps.z(), -n.velocity_mps.z(), 1e-12);
    // The body's forward axis is the same line in both frames; the ENU yaw
    // is pi/2 minus the NED one.
    const Eigen::Vector3d fe = e.orientation * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d fn = n.orientation * Eigen::Vector3d::UnitX();
    EXPECT_LT((fe - Eigen::Vector3d(fn.y(), fn.x(), -fn.z())).norm(), 1e-9);
    const double yaw_e = std::atan2(fe.y(), fe.x()), yaw_n = std::atan2(fn.y(), fn.x());
    worst_heading =
        std::max(worst_heading, std::abs(std::remainder(yaw_e - (M_PI / 2 - yaw_n), 2 * M_PI)));
    // The logged velocity against the positions' central difference.
    if (i > 0 && i + 1 < ned.size()) {
      const TrajectorySample &a = ned.samples[i - 1], &b = ned.samples[i + 1];
      const Eigen::Vector3d fd = (b.position_m - a.position_m) / (b.t_s - a.t_s);
      worst_velocity = std::max(worst_velocity, (fd - n.velocity_mps).norm());
    }
  }
  EXPECT_LT(worst_heading, 1e-9);
  EXPECT_LT(worst_velocity, 0.5);  // m/s, at 10 Hz on a real flight.
}

TEST_F(UlogTest, ATopicThatIsNotThereListsTheOnesThatAre) {
  TrajectoryReadOptions options;
  options.topic = "vehicle_odometry";
  try {
    ReadTrajectory(SourcePath(kSample), options);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no topic 'vehicle_odometry:0'"), std::string::npos) << what;
    EXPECT_NE(what.find("vehicle_local_position:0 (678)"), std::string::npos) << what;
  }
  options.topic = "vehicle_local_position_setpoint";  // Subscribed, never written.
  try {
    ReadTrajectory(SourcePath(kSample), options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is subscribed but has no samples"), std::string::npos);
  }
  options.topic = "vehicle_local_position:x";
  EXPECT_THROW(ReadTrajectory(SourcePath(kSample), options), Error);
}

TEST_F(UlogTest, EveryTopicOfTheWrittenLogIsWhatWasWritten) {
  struct Case {
    std::string topic, expected, frame;
  };
  for (const Case& c :
       {Case{"", "vehicle_local_position", "enu"},
        Case{"vehicle_local_position", "vehicle_local_position_ned", "ned"},
        Case{"vehicle_odometry", "odom0", "enu"},
        Case{"vehicle_odometry:1", "odom1", "enu"},  // Body-frame velocity.
        Case{"vehicle_local_position_setpoint", "vehicle_local_position_setpoint", "enu"}}) {
    SCOPED_TRACE(c.topic + " " + c.frame);
    TrajectoryReadOptions options;
    options.topic = c.topic;
    options.frame = c.frame;
    options.derive_missing = false;
    TrajectoryReadSummary summary;
    const Trajectory t = ReadTrajectory(Written(), options, &summary);
    ExpectSameSamples(t, Expected(c.expected));
    EXPECT_EQ(t.velocity_source, "logged");
    // The setpoints in velocity control (x, y NaN) are left out, counted.
    EXPECT_EQ(summary.unset_samples, c.expected == "vehicle_local_position_setpoint" ? 3 : 0);
    EXPECT_EQ(summary.bad_rows, 0);
    // The local position's estimates marked invalid are left out, counted,
    // and its resets reported in the frame read (the writer's own NED to ENU).
    const bool local = c.expected.rfind("vehicle_local_position", 0) == 0 &&
                       c.expected != "vehicle_local_position_setpoint";
    EXPECT_EQ(summary.invalid_samples, local ? expected_["invalid_samples"].get<int64_t>() : 0);
    if (c.expected == "odom0") {  // vehicle_odometry's reset_counter: a reset, its jump unknown.
      const auto& times = expected_["odometry_resets"];
      ASSERT_EQ(summary.estimator_resets.size(), times.size());
      for (size_t r = 0; r < times.size(); ++r) {
        EXPECT_NEAR(summary.estimator_resets[r].t_s, times[r].get<double>(), 1e-9);
        EXPECT_EQ(summary.estimator_resets[r].axes, "any");
        EXPECT_TRUE(summary.estimator_resets[r].delta_m.array().isNaN().all());
      }
      continue;
    }
    const auto& resets = expected_["estimator_resets"];
    ASSERT_EQ(summary.estimator_resets.size(), local ? resets.size() : 0u);
    for (size_t r = 0; r < summary.estimator_resets.size(); ++r) {
      const EstimatorReset& got = summary.estimator_resets[r];
      EXPECT_NEAR(got.t_s, resets[r]["t_s"].get<double>(), 1e-9);
      EXPECT_EQ(got.axes, resets[r]["axes"]);
      Eigen::Vector3d delta(resets[r]["delta_m"][0], resets[r]["delta_m"][1],
                            resets[r]["delta_m"][2]);
      if (c.frame == "ned") delta = Eigen::Vector3d(delta.y(), delta.x(), -delta.z());
      EXPECT_LT((got.delta_m - delta).norm(), 1e-6) << got.delta_m.transpose();
    }
  }
}

// The acceleration, which the ULog does not log, derived from positions
// that jump at the estimator's two resets (the writer shifts them by
// delta_xy and delta_z from there on): fitted on either side of each jump,
// so it follows the writer's closed form, (-0.75 sin(t / 2), -0.5 cos(t / 2),
// 0) m/s^2 in ENU, at every sample. Fitted across the jumps it would be off
// by about 2 jump / window^2 there.
TEST_F(UlogTest, TheDerivedAccelerationDoesNotJumpAtTheResets) {
  TrajectoryReadSummary summary;
  const Trajectory t = ReadTrajectory(Written(), {}, &summary);
  ASSERT_EQ(summary.estimator_resets.size(), 2u);
  EXPECT_EQ(t.acceleration_source, "derived");
  const double start_s = 1e-6 * expected_["start_us"].get<double>();
  double worst_mps2 = 0.0;
  for (const TrajectorySample& s : t.samples) {
    const double tau = s.t_s - start_s;
    const Eigen::Vector3d a(-0.75 * std::sin(0.5 * tau), -0.5 * std::cos(0.5 * tau), 0.0);
    worst_mps2 = std::max(worst_mps2, (s.acceleration_mps2 - a).norm());
  }
  EXPECT_LT(worst_mps2, 0.1);
}

// A velocity marked invalid at one kept sample (v_xy_valid false) is not read
// as logged: none (derive_missing off) or derived from the positions; with
// keep_invalid_estimates it is.
TEST_F(UlogTest, AVelocityMarkedInvalidIsNotReadAsLogged) {
  TrajectoryReadOptions options;
  options.topic = "vehicle_local_position:1";
  options.derive_missing = false;
  TrajectoryReadSummary summary;
  const Trajectory positions = ReadTrajectory(Written(), options, &summary);
  const Trajectory expected = Expected("vehicle_local_position_1");
  ASSERT_EQ(positions.size(), expected.size());
  EXPECT_EQ(summary.invalid_samples, 0);
  EXPECT_FALSE(positions.has_velocity);
  EXPECT_EQ(positions.velocity_source, "");
  for (size_t i = 0; i < positions.size(); ++i) {
    EXPECT_LT((positions.samples[i].position_m - expected.samples[i].position_m).norm(), 1e-6);
    EXPECT_EQ(positions.samples[i].velocity_mps, Eigen::Vector3d::Zero());
  }
  options.derive_missing = true;
  EXPECT_EQ(ReadTrajectory(Written(), options).velocity_source, "derived");
  options.derive_missing = false;
  options.keep_invalid_estimates = true;
  ExpectSameSamples(ReadTrajectory(Written(), options), expected);
  EXPECT_EQ(ReadTrajectory(Written(), options).velocity_source, "logged");
}

// With keep_invalid_estimates every local position is read, the invalid ones
// as logged, and the resets between kept samples are still reported.
TEST_F(UlogTest, InvalidEstimatesAreReadWhenKept) {
  TrajectoryReadOptions options;
  options.derive_missing = false;
  options.keep_invalid_estimates = true;
  TrajectoryReadSummary summary;
  const Trajectory all = ReadTrajectory(Written(), options, &summary);
  const Trajectory valid = Expected("vehicle_local_position");
  EXPECT_EQ(static_cast<int64_t>(all.size()),
            static_cast<int64_t>(valid.size()) + expected_["invalid_samples"].get<int64_t>());
  EXPECT_EQ(summary.invalid_samples, 0);
  EXPECT_EQ(summary.estimator_resets.size(), expected_["estimator_resets"].size() + 1);
  // The extra one: the reset at the horizontal fix, between the first
  // (invalid) samples and the first valid one, by the writer's 5 m north, 2 m
  // west (ENU: -2 east, 5 north).
  EXPECT_EQ(summary.estimator_resets.front().axes, "xy");
  EXPECT_LT((summary.estimator_resets.front().delta_m - Eigen::Vector3d(-2, 5, 0)).norm(), 1e-6);
  for (const TrajectorySample& v : valid.samples) {
    EXPECT_TRUE(std::any_of(all.samples.begin(), all.samples.end(), [&](const TrajectorySample& a) {
      return std::abs(a.t_s - v.t_s) < 1e-9 && (a.position_m - v.position_m).norm() < 1e-6;
    }));
  }
}

TEST_F(UlogTest, InfoOfTheWrittenLogHoldsEveryMessageKind) {
  const LogInfo info = ReadLogInfo(Written());
  std::map<std::string, int64_t> counts;
  for (const LogTopicInfo& t : info.topics) {
    counts[t.name + (t.multi_id > 0 ? ":" + std::to_string(t.multi_id) : "")] = t.count;
  }
  const auto& c = expected_["counts"];
  EXPECT_EQ(counts.at("vehicle_local_position"), c["vehicle_local_position"]);  // Appended too.
  EXPECT_EQ(counts.at("vehicle_attitude"), c["vehicle_attitude"]);  // With trailing padding.
  EXPECT_EQ(counts.at("vehicle_odometry"), c["vehicle_odometry:0"]);
  EXPECT_EQ(counts.at("vehicle_odometry:1"), c["vehicle_odometry:1"]);
  EXPECT_EQ(counts.at("position_setpoint_triplet"), c["position_setpoint_triplet"]);  // Removed.
  for (const auto& [key, value] : expected_["info"].items()) {
    const auto it = std::find_if(info.info.begin(), info.info.end(),
                                 [&](const auto& kv) { return kv.first == key; });
    ASSERT_NE(it, info.info.end()) << key;
    EXPECT_EQ(it->second, value.get<std::string>()) << key;
  }
  EXPECT_EQ(info.dropouts_ms, expected_["dropouts_ms"].get<std::vector<int>>());
  EXPECT_EQ(info.parameters, expected_["parameters"].get<int64_t>());
  ASSERT_EQ(info.messages.size(), 2u);
  EXPECT_EQ(info.messages[0], "0:00:01 INFO: Takeoff detected");
  EXPECT_EQ(info.messages[1], "0:00:02 WARNING: low battery");  // Tagged.
  EXPECT_DOUBLE_EQ(info.start_s, 1.0);
  EXPECT_DOUBLE_EQ(info.end_s, 1e-6 * expected_["last_us"].get<double>());
  EXPECT_EQ(info.corrupt_messages, 0);
}

// Found by fuzz_ulog (tests/fuzz/regressions/ulog/huge_timestamp.ulg): a
// logged string stamped 2.7e12 s; its clock text overflowed an int.
TEST_F(UlogTest, TimesPrintAtAnyMagnitude) {
  EXPECT_EQ(ClockText(112.9), "0:01:52");
  EXPECT_EQ(ClockText(-61.0), "-0:01:01");
  EXPECT_EQ(ClockText(2.66613e12), "740591666:40:00");
  EXPECT_EQ(ClockText(1e300), "2500000000000000:00:00");
  EXPECT_EQ(ClockText(std::nan("")), "?");
  const LogInfo info = ReadLogInfo(SourcePath("tests/fuzz/regressions/ulog/huge_timestamp.ulg"));
  EXPECT_FALSE(info.messages.empty());
}

// Byte offsets of the written log's messages (size u16, type u8 after the
// 16-byte header).
std::vector<std::pair<size_t, char>> Messages(const std::string& bytes) {
  std::vector<std::pair<size_t, char>> out;
  for (size_t at = 16; at + 3 <= bytes.size();) {
    const size_t size = static_cast<uint8_t>(bytes[at]) | static_cast<uint8_t>(bytes[at + 1]) << 8;
    out.emplace_back(at, bytes[at + 2]);
    at += 3 + size;
  }
  return out;
}

void ExpectError(const std::string& path, const std::string& expected,
                 TrajectoryReadOptions options = {}) {
  try {
    ReadTrajectory(path, options);
    FAIL() << "no error for " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(expected), std::string::npos) << what;
  }
}

TEST_F(UlogTest, MalformedLogsAreErrorsNamingTheFileAndTheByte) {
  const std::string bytes = test::Slurp(Written());
  const auto messages = Messages(bytes);
  const auto write = [&](const std::string& name, const std::string& data) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << data;
    return path;
  };
  // Cut inside a data message: an error; with skip_bad_rows what comes
  // before is kept and the cut counted.
  size_t cut = 0;
  for (const auto& [at, type] : messages) {
    if (type == 'D' && at > bytes.size() / 2) {
      cut = at + 5;
      break;
    }
  }
  const std::string truncated = write("truncated.ulg", bytes.substr(0, cut));
  ExpectError(truncated, "truncated");
  TrajectoryReadOptions skip;
  skip.skip_bad_rows = true;
  TrajectoryReadSummary summary;
  const Trajectory kept = ReadTrajectory(truncated, skip, &summary);
  EXPECT_GT(kept.size(), 10u);
  EXPECT_LT(kept.size(), 51u);
  EXPECT_EQ(summary.bad_rows, 1);
  // Cut in the definitions: an error even with skip_bad_rows.
  ExpectError(write("cut_definitions.ulg", bytes.substr(0, messages[3].first + 4)), "truncated",
              skip);
  // A nested type no format defines.
  std::string unknown = bytes;
  const size_t nested = unknown.find("position_setpoint previous");
  ASSERT_NE(nested, std::string::npos);
  unknown.replace(nested, 17, "position_setpoinX");
  ExpectError(write("unknown_type.ulg", unknown), "which no format defines");
  // Not a ULog; an incompatible flag eva does not know.
  ExpectError(write("magic.ulg", "ULog" + bytes.substr(7)), "not a ULog file");
  std::string flags = bytes;
  ASSERT_EQ(messages[0].second, 'B');
  flags[messages[0].first + 3 + 8] |= 0x02;  // incompat_flags[0] bit 1.
  ExpectError(write("flags.ulg", flags), "an incompatible flag");
  // The real log: cut, and with a format naming a type no format defines.
  for (const test::CorruptLog& log : test::WriteCorruptLogs(dir_)) {
    if (log.path.find(".ulg") == std::string::npos) continue;
    SCOPED_TRACE(log.name);
    TrajectoryReadOptions options;
    options.topic = log.topic;
    ExpectError(log.path, log.expected, options);
  }
  // A bad --frame.
  TrajectoryReadOptions frame;
  frame.frame = "nwu";
  ExpectError(Written(), "--frame", frame);
}

}  // namespace
}  // namespace eva
