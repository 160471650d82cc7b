#include "eva/map/pcd_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"

namespace eva {
namespace {

// Reads one scalar field of PCL type `datatype` as a double.
double ReadScalar(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { int8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::UINT8: { uint8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::INT16: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::UINT16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::INT32: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::UINT32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::nan("");
  }
}

size_t ScalarSize(uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

std::string EncodingOf(const std::string& path) {
  // The DATA line of the header names the encoding; PCL does not report it.
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int i = 0; i < 64 && std::getline(in, line); ++i) {
    if (line.rfind("DATA", 0) == 0) {
      std::string enc = line.substr(4);
      enc.erase(0, enc.find_first_not_of(" \t"));
      enc.erase(enc.find_last_not_of(" \t\r") + 1);
      return enc;
    }
  }
  return "";
}

}  // namespace

std::vector<Eigen::Vector3d> ReadPcdPoints(const std::string& path, PcdReadSummary* summary) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw Error(path + ": empty file");

  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  // PCL reports its own problems on the console; eva reports one clear message.
  const pcl::console::VERBOSITY_LEVEL old_level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int status = -1;
  try {
    status = reader.read(path, cloud);
  } catch (const std::exception& e) {
    pcl::console::setVerbosityLevel(old_level);
    throw Error(path + ": not a readable PCD file (" + e.what() + ")");
  }
  pcl::console::setVerbosityLevel(old_level);
  if (status < 0) {
    throw Error(path + ": not a readable PCD file (bad header, or data truncated or corrupt)");
  }

  const pcl::PCLPointField* xyz[3] = {nullptr, nullptr, nullptr};
  std::string names;
  for (const auto& f : cloud.fields) {
    names += (names.empty() ? "" : " ") + f.name;
    for (int a = 0; a < 3; ++a) {
      if (f.name == std::string(1, "xyz"[a])) xyz[a] = &f;
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (xyz[a] == nullptr) {
      throw Error(path + ": PCD has no '" + std::string(1, "xyz"[a]) + "' field (fields: " + names +
                  ")");
    }
    const size_t size = ScalarSize(xyz[a]->datatype);
    if (size == 0 || xyz[a]->offset + size > cloud.point_step) {
      throw Error(path + ": PCD field '" + xyz[a]->name + "' has an unsupported type or offset");
    }
  }
  const int64_t n = static_cast<int64_t>(cloud.width) * cloud.height;
  if (static_cast<uint64_t>(n) * cloud.point_step > cloud.data.size()) {
    throw Error(path + ": PCD declares " + std::to_string(n) + " points but holds data for fewer");
  }

  std::vector<Eigen::Vector3d> points;
  points.reserve(n);
  int64_t skipped = 0;
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t* base = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = ReadScalar(base + xyz[a]->offset, xyz[a]->datatype);
    if (!p.allFinite()) {
      ++skipped;
      continue;
    }
    points.push_back(p);
  }
  if (summary != nullptr) {
    summary->points_in_file = n;
    summary->skipped_points = skipped;
    summary->encoding = EncodingOf(path);
    summary->fields = names;
  }
  return points;
}

void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                    bool overwrite) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) {
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  }
  cloud.width = static_cast<uint32_t>(cloud.size());
  cloud.height = 1;
  WriteFileAtomically(path, overwrite, [&](const std::string& tmp) {
    if (pcl::io::savePCDFileBinary(tmp, cloud) != 0) throw Error(path + ": PCD write failed");
  });
}

}  // namespace eva
