// OptiTrack Motive CSV exports, on a real one (tests/data/logs: pathviewr's
// example export of three rigid bodies, Motive format 1.23, with frames
// where a body was not tracked), against an independent reader
// (tests/data/motive_reference.py, Python's csv module), with the export's
// settings changed the way another export would write them.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "corrupt_logs.h"
#include "eva/common/error.h"
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

using test::ScratchDir;
using test::SourcePath;

const std::string kExport = "tests/data/logs/motive_pathviewr_example.csv";

Trajectory Read(const std::string& path, const std::string& topic, const std::string& frame,
                TrajectoryReadSummary* summary = nullptr) {
  TrajectoryReadOptions options;
  options.topic = topic;
  options.frame = frame;
  options.derive_missing = false;
  return ReadTrajectory(path, options, summary);
}

// The export with its first line's `from` replaced by `to`.
std::string Rewritten(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = test::Slurp(SourcePath(kExport));
  const size_t at = text.find(from);
  EXPECT_LT(at, text.find('\n'));
  text.replace(at, from.size(), to);
  const std::string path = dir + "/" + std::to_string(std::hash<std::string>()(to)) + ".csv";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void ExpectError(const std::string& path, const std::string& topic, const std::string& frame,
                 const std::string& expected) {
  try {
    Read(path, topic, frame);
    FAIL() << "no error, expected: " << expected;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(MotiveFormat, RigidBodiesAreWhatAnIndependentReaderReadsInBothFrames) {
  const std::string dir = ScratchDir("motive_reference");
  struct Case {
    std::string body;
    size_t tracked, untracked;
  };
  for (const Case& c :
       {Case{"device02", 933, 1}, Case{"device03", 932, 2}, Case{"device05", 748, 186}}) {
    for (const std::string frame : {"enu", "motive"}) {
      SCOPED_TRACE(c.body + " " + frame);
      TrajectoryReadSummary summary;
      const Trajectory ours = Read(SourcePath(kExport), c.body, frame, &summary);
      EXPECT_EQ(summary.format, "motive");
      EXPECT_EQ(summary.topic, c.body);
      EXPECT_EQ(summary.unset_samples, static_cast<int64_t>(c.untracked));
      const std::string csv = dir + "/" + c.body + "_" + frame + ".csv";
      ASSERT_EQ(test::RunPython("motive_reference.py", "'" + SourcePath(kExport) + "' " + c.body +
                                                           " " + frame + " " + csv),
                0);
      TrajectoryReadOptions plain;
      plain.derive_missing = false;
      const Trajectory reference = ReadTrajectory(csv, plain);
      ASSERT_EQ(ours.size(), c.tracked);
      ASSERT_EQ(reference.size(), c.tracked);
      for (size_t i = 0; i < ours.size(); ++i) {
        EXPECT_EQ(ours.samples[i].t_s, reference.samples[i].t_s) << i;
        EXPECT_EQ(ours.samples[i].position_m, reference.samples[i].position_m) << i;
        EXPECT_LE(ours.samples[i].orientation.angularDistance(reference.samples[i].orientation),
                  1e-12)
            << i;
      }
    }
  }
  // Y up turned Z up: device05's first frame, by hand (position (0.17308,
  // 0.242512, 2.660563), rotation (0.006719, 0.944055, -0.116648, 0.308395)).
  const Trajectory enu = Read(SourcePath(kExport), "device05", "enu");
  EXPECT_EQ(enu.samples[0].position_m, Eigen::Vector3d(0.17308, -2.660563, 0.242512));
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(0.308395, 0.006719, 0.116648, 0.944055).normalized();
  EXPECT_LE(enu.samples[0].orientation.angularDistance(q), 1e-12);
}

TEST(MotiveFormat, LengthUnitsAreConvertedAndTheHeaderIsChecked) {
  const std::string dir = ScratchDir("motive_settings");
  const Trajectory metres = Read(SourcePath(kExport), "device02", "motive");
  const Trajectory millimetres =
      Read(Rewritten(dir, "Length Units,Meters", "Length Units,Millimeters"), "device02", "motive");
  ASSERT_EQ(millimetres.size(), metres.size());
  for (size_t i = 0; i < metres.size(); ++i) {
    EXPECT_NEAR((millimetres.samples[i].position_m * 1e3 - metres.samples[i].position_m).norm(),
                0.0, 1e-12);
  }
  ExpectError(Rewritten(dir, "Rotation Type,Quaternion", "Rotation Type,XYZ"), "device02", "enu",
              ":1: Rotation Type 'XYZ': eva reads quaternions");
  ExpectError(Rewritten(dir, "Length Units,Meters", "Length Units,Inches"), "device02", "enu",
              ":1: Length Units 'Inches' (Meters, Centimeters or Millimeters)");
  ExpectError(SourcePath(kExport), "", "enu",
              "3 rigid bodies (device02, device03, device05): name one with --topic");
  ExpectError(SourcePath(kExport), "device04", "enu",
              "no rigid body 'device04' (rigid bodies: device02, device03, device05)");
  ExpectError(SourcePath(kExport), "device02", "ned",
              "--frame 'ned' is neither enu (Motive's Y-up axes turned Z up) nor motive");
  // A frame with a cell of its rigid body cut out is a bad row.
  std::string text = test::Slurp(SourcePath(kExport));
  const size_t row = text.find("\n72212,722.12,");
  const size_t cell = text.find(',', row + 15);
  text.erase(cell + 1, text.find(',', cell + 1) - cell - 1);
  const std::string partial = dir + "/partial.csv";
  std::ofstream(partial, std::ios::binary) << text;
  ExpectError(partial, "device02", "enu",
              "partial.csv:10: the rigid body's rotation and position are partly empty");
  // eva's own CSV is not taken for an export.
  TrajectoryReadSummary summary;
  TrajectoryReadOptions plain;
  ReadTrajectory(SourcePath("datasets/flights/forest-0.16-seed1/flight.csv"), plain, &summary);
  EXPECT_EQ(summary.format, "csv");
}

TEST(MotiveFormat, LogInfoListsTheRigidBodiesAndTheExportSettings) {
  const LogInfo info = ReadLogInfo(SourcePath(kExport));
  EXPECT_EQ(info.format, "motive");
  ASSERT_EQ(info.topics.size(), 3u);
  EXPECT_EQ(info.topics[0].name, "device02");
  EXPECT_EQ(info.topics[0].count, 933);
  EXPECT_EQ(info.topics[2].count, 748);
  EXPECT_DOUBLE_EQ(info.start_s, 722.1);
  EXPECT_DOUBLE_EQ(info.end_s, 1051.0);
  std::map<std::string, std::string> settings(info.info.begin(), info.info.end());
  EXPECT_EQ(settings["Take Name"], "sept-18_mixed-group_16-30");
  EXPECT_EQ(settings["Length Units"], "Meters");
  EXPECT_EQ(settings["Format Version"], "1.23");
}

}  // namespace
}  // namespace eva
