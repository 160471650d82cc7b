#include "eva/map/pcd_io.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "eva/common/error.h"
#include "test_util.h"

namespace eva {
namespace {

pcl::PointCloud<pcl::PointXYZINormal> CloudWithNaNs() {
  pcl::PointCloud<pcl::PointXYZINormal> cloud;
  for (int i = 0; i < 500; ++i) {
    pcl::PointXYZINormal p;
    p.x = 0.01f * i;
    p.y = -0.5f + 0.003f * i;
    p.z = std::sin(0.1f * i);
    p.intensity = static_cast<float>(i);
    p.normal_x = 1.0f;
    if (i % 50 == 7) p.y = std::numeric_limits<float>::quiet_NaN();
    cloud.push_back(p);
  }
  return cloud;
}

TEST(PcdIoTest, ReadsFilesWrittenByPclInEveryEncoding) {
  const std::string dir = test::ScratchDir("pcd_encodings");
  const auto cloud = CloudWithNaNs();
  const std::string files[3] = {dir + "/a.pcd", dir + "/b.pcd", dir + "/c.pcd"};
  ASSERT_EQ(pcl::io::savePCDFileASCII(files[0], cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(files[1], cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(files[2], cloud), 0);
  const char* encodings[3] = {"ascii", "binary", "binary_compressed"};
  for (int f = 0; f < 3; ++f) {
    PcdReadSummary s;
    const auto points = ReadPcdPoints(files[f], &s);
    EXPECT_EQ(s.encoding, encodings[f]);
    EXPECT_EQ(s.points_in_file, 500);
    EXPECT_EQ(s.skipped_points, 10);
    ASSERT_EQ(points.size(), 490u);
    size_t k = 0;
    for (const auto& p : cloud) {
      if (!std::isfinite(p.y)) continue;
      EXPECT_NEAR(points[k].x(), p.x, 1e-6 + 1e-6 * std::abs(p.x));
      EXPECT_NEAR(points[k].z(), p.z, 1e-6);
      ++k;
    }
  }
}

TEST(PcdIoTest, ReadsDoublePrecisionCoordinates) {
  const std::string path = test::ScratchDir("pcd_double") + "/d.pcd";
  std::ofstream(path) << "VERSION 0.7\nFIELDS intensity x y z\nSIZE 4 8 8 8\nTYPE F F F F\n"
                         "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
                         "DATA ascii\n7 1.25 -2.5 3.0000000001\n8 4 5 6\n";
  const auto points = ReadPcdPoints(path, nullptr);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0], Eigen::Vector3d(1.25, -2.5, 3.0000000001));
}

TEST(PcdIoTest, ReadsTheShippedKumarRoboticsMaps) {
  PcdReadSummary s;
  const auto forest = ReadPcdPoints(test::SourcePath("maps/kr_forest_70.pcd"), &s);
  EXPECT_EQ(forest.size(), 107383u);
  EXPECT_EQ(s.encoding, "binary");
  EXPECT_EQ(s.fields, "x y z normal_x normal_y normal_z");
  const auto lab = ReadPcdPoints(test::SourcePath("maps/kr_indoor_lab.pcd"), &s);
  EXPECT_EQ(lab.size(), 15623u);
  EXPECT_EQ(s.encoding, "ascii");
  // The lab spans 7.9 x 15.9 x 2.9 m.
  Eigen::Vector3d lo = lab[0], hi = lab[0];
  for (const auto& p : lab) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 7.9, 0.15);
  EXPECT_NEAR(hi.y() - lo.y(), 15.9, 0.15);
}

void ExpectErrorMentioning(const std::string& path, const std::string& words) {
  try {
    ReadPcdPoints(path, nullptr);
    FAIL() << "expected an error for " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(PcdIoTest, BadFilesGiveAClearError) {
  const std::string dir = test::ScratchDir("pcd_bad");
  ExpectErrorMentioning(dir + "/missing.pcd", "no such file");
  std::ofstream(dir + "/empty.pcd").close();
  ExpectErrorMentioning(dir + "/empty.pcd", "empty");
  std::ofstream(dir + "/garbage.pcd") << "this is not a point cloud\n1 2 3\n";
  ExpectErrorMentioning(dir + "/garbage.pcd", "PCD");
  std::ofstream(dir + "/noz.pcd") << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                     "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  ExpectErrorMentioning(dir + "/noz.pcd", "'z'");
  const std::string ascii_header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "POINTS 2\nDATA ascii\n";
  std::ofstream(dir + "/word.pcd") << ascii_header << "1 2 3\n1 abc 3\n";
  ExpectErrorMentioning(dir + "/word.pcd", ":11: 'abc' is not a number");
  std::ofstream(dir + "/short.pcd") << ascii_header << "1 2 3\n";
  ExpectErrorMentioning(dir + "/short.pcd", "1 of 2 points");
  std::ofstream(dir + "/wide.pcd") << ascii_header << "1 2 3\n1 2 3 4\n";
  ExpectErrorMentioning(dir + "/wide.pcd", ":11: 4 values");
  std::ofstream(dir + "/types.pcd")
      << "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n";
  ExpectErrorMentioning(dir + "/types.pcd", "TYPE F with SIZE 3");
  // A binary file cut in the middle of its data.
  const std::string full = dir + "/full.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinary(full, CloudWithNaNs()), 0);
  const auto size = std::filesystem::file_size(full);
  std::filesystem::copy_file(full, dir + "/cut.pcd");
  std::filesystem::resize_file(dir + "/cut.pcd", size - 4000);
  ExpectErrorMentioning(dir + "/cut.pcd", "PCD");
  const std::string compressed = dir + "/comp.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(compressed, CloudWithNaNs()), 0);
  std::filesystem::resize_file(compressed, std::filesystem::file_size(compressed) - 100);
  ExpectErrorMentioning(compressed, "PCD");
}

TEST(PcdIoTest, WriteThenReadRoundTripsAndRefusesToOverwrite) {
  const std::string path = test::ScratchDir("pcd_write") + "/w.pcd";
  const std::vector<Eigen::Vector3d> points = {{1, 2, 3}, {-0.5, 0.25, 8}};
  WritePcdPoints(path, points, false);
  const auto back = ReadPcdPoints(path, nullptr);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1], points[1]);
  EXPECT_THROW(WritePcdPoints(path, {{0, 0, 0}}, false), Error);
  EXPECT_EQ(ReadPcdPoints(path, nullptr).size(), 2u);  // Untouched.
  WritePcdPoints(path, {{0, 0, 0}}, true);
  EXPECT_EQ(ReadPcdPoints(path, nullptr).size(), 1u);
}

// Found by the fuzzer (tests/fuzz/regressions/pcd): a header starting with a
// blank line ("\r" alone), where PCL stops reading the header and then reads
// the data with no layout.
TEST(PcdIoTest, RejectsABlankHeaderLine) {
  const std::string path = test::ScratchDir("pcd_blank") + "/blank.pcd";
  std::ofstream(path)
      << "\r\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n";
  try {
    ReadPcdPoints(path, nullptr);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1: blank line in the PCD header");
  }
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

// Found by the fuzzer (tests/fuzz/regressions/pcd): a second header after
// DATA, which PCL would read as the layout (and allocate terabytes for).
TEST(PcdIoTest, RejectsHeaderLinesAfterData) {
  const std::string path = test::SourcePath("tests/fuzz/regressions/pcd/header_after_data.pcd");
  try {
    ReadPcdPoints(path, nullptr);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":12: PCD header line 'SIZE' after DATA"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

// Found by the fuzzer (tests/fuzz/regressions/pcd): WIDTH x HEIGHT beyond 64
// bits in eva's own layout check.
TEST(PcdIoTest, RejectsAPointCountBeyondTwoToTheForty) {
  const std::string path = test::ScratchDir("pcd_overflow") + "/big.pcd";
  std::ofstream(path) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 222222223030\nHEIGHT 122222222\nPOINTS 1\nDATA binary\n";
  try {
    ReadPcdPoints(path, nullptr);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": PCD header: WIDTH x HEIGHT is over 2^40 points");
  }
}

}  // namespace
}  // namespace eva
