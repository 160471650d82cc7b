#include "eva/map/pcd_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"

namespace eva {
namespace {

// Reads one scalar field of PCL type `datatype` as a double.
double ReadScalar(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::INT16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default:
      return std::nan("");
  }
}

size_t ScalarSize(uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32:
      return 4;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

// What eva checks of a PCD file before PCL parses it: PCL's reader trusts the
// header and crashes on some malformed files, so the header's consistency and
// the data's size are verified first.
struct PcdLayout {
  std::string encoding;
  std::string fields;  // FIELDS, space separated.
  int64_t points = 0;
  // Binary data: where they start, a point's bytes, and x, y, z's offsets
  // and PCL types in a point (-1: no such field).
  uint64_t data_offset = 0;
  int64_t step = 0;
  int64_t xyz_offset[3] = {-1, -1, -1};
  uint8_t xyz_type[3] = {0, 0, 0};
};

int64_t ParseCount(const std::string& path, const std::string& key, const std::string& value) {
  size_t used = 0;
  long long v = -1;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || v < 0 || v > (1LL << 40)) {
    throw Error(path + ": PCD header: " + key + " must be a non-negative integer, got '" + value +
                "'");
  }
  return v;
}

PcdLayout CheckPcdFile(const std::string& path, uint64_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::vector<std::string>> header;
  std::string line;
  uint64_t data_offset = 0;
  bool have_data = false;
  int header_lines = 0;
  for (int number = 1; number <= 100 && std::getline(in, line); ++number) {
    header_lines = number;
    data_offset += line.size() + 1;
    if (line.empty()) continue;  // PCL skips empty lines...
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      // ...but stops reading the header at a blank one ("\r" alone, say),
      // and then reads the file with no layout (a fuzzed file crashed it).
      throw Error(path + ":" + std::to_string(number) + ": blank line in the PCD header");
    }
    if (line.back() == '\r') line.pop_back();
    if (line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    std::vector<std::string> values;
    while (words >> word) values.push_back(word);
    static const char* kKeys[] = {"VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
                                  "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      throw Error(path + ":" + std::to_string(number) + ": not a PCD header line: '" +
                  line.substr(0, 60) + "'");
    }
    const std::string canonical = key == "COLUMNS" ? "FIELDS" : key;
    // PCL reads a repeated key again, in order, with the fields of the time
    // (a fuzzed file with two FIELDS lines crashed it): each key once.
    if (header.count(canonical) != 0) {
      throw Error(path + ":" + std::to_string(number) + ": PCD header: repeated '" + canonical +
                  "' line");
    }
    header[canonical] = values;
    if (key == "DATA") {
      have_data = true;
      break;
    }
  }
  if (!have_data) throw Error(path + ": not a PCD file (no DATA line in the header)");
  if (header["DATA"].empty() || header["DATA"][0] != "ascii") {
    // PCL's reader goes on reading header lines after DATA (skipping empty and
    // '#' lines) until one does not start with a header key, and lets them
    // redefine the layout: such a file would be read with another layout than
    // the one checked here (a fuzzed file made PCL allocate terabytes).
    static const char* kPrefixes[] = {"VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
                                      "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    std::ifstream after(path, std::ios::binary);
    after.seekg(static_cast<std::streamoff>(data_offset));
    for (int number = header_lines + 1; std::getline(after, line); ++number) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const size_t start = line.find_first_not_of("\t ");
      if (start == std::string::npos || line[start] == '#') continue;
      for (const char* prefix : kPrefixes) {
        if (line.compare(start, std::strlen(prefix), prefix) == 0) {
          throw Error(path + ":" + std::to_string(number) + ": PCD header line '" +
                      std::string(prefix) + "' after DATA");
        }
      }
      break;
    }
  }
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH"}) {
    if (header[key].empty())
      throw Error(path + ": PCD header has no " + std::string(key) + " line");
  }
  const size_t fields = header["FIELDS"].size();
  std::vector<std::string> counts = header["COUNT"];
  if (counts.empty()) counts.assign(fields, "1");
  if (header["SIZE"].size() != fields || header["TYPE"].size() != fields ||
      counts.size() != fields) {
    throw Error(path +
                ": PCD header: FIELDS, SIZE, TYPE and COUNT list different numbers of entries");
  }
  int64_t step = 0;
  std::pair<int64_t, uint8_t> xyz_fields[3] = {{-1, 0}, {-1, 0}, {-1, 0}};
  for (size_t i = 0; i < fields; ++i) {
    const int64_t size = ParseCount(path, "SIZE", header["SIZE"][i]);
    const std::string& type = header["TYPE"][i];
    const bool ok =
        (type == "F" && (size == 4 || size == 8)) ||
        ((type == "I" || type == "U") && (size == 1 || size == 2 || size == 4 || size == 8));
    if (!ok)
      throw Error(path + ": PCD header: field '" + header["FIELDS"][i] + "' has TYPE " + type +
                  " with SIZE " + header["SIZE"][i]);
    const int64_t count = ParseCount(path, "COUNT", counts[i]);
    if (count < 1 || count > 100000) throw Error(path + ": PCD header: COUNT out of range");
    for (int a = 0; a < 3; ++a) {
      // Streamed when float or double (type 0: read through PCL).
      if (header["FIELDS"][i] == std::string(1, "xyz"[a]) && xyz_fields[a].first < 0) {
        const uint8_t float_type =
            size == 4 ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::FLOAT64;
        xyz_fields[a] = {step, type == "F" ? float_type : uint8_t{0}};
      }
    }
    step += size * count;
  }
  const int64_t width = ParseCount(path, "WIDTH", header["WIDTH"][0]);
  const int64_t height =
      header["HEIGHT"].empty() ? 1 : ParseCount(path, "HEIGHT", header["HEIGHT"][0]);
  PcdLayout layout;
  if (height != 0 && width > (int64_t{1} << 40) / height) {
    throw Error(path + ": PCD header: WIDTH x HEIGHT is over 2^40 points");
  }
  layout.points = width * height;
  if (!header["POINTS"].empty() &&
      ParseCount(path, "POINTS", header["POINTS"][0]) != layout.points) {
    throw Error(path + ": PCD header: POINTS differs from WIDTH x HEIGHT");
  }
  layout.encoding = header["DATA"].empty() ? "" : header["DATA"][0];
  layout.data_offset = data_offset;
  for (const std::string& name : header["FIELDS"]) {
    layout.fields += (layout.fields.empty() ? "" : " ") + name;
  }
  layout.step = step;
  for (int a = 0; a < 3; ++a) {
    layout.xyz_offset[a] = xyz_fields[a].first;
    layout.xyz_type[a] = xyz_fields[a].second;
  }
  const uint64_t data = static_cast<uint64_t>(layout.points) * static_cast<uint64_t>(step);
  if (layout.encoding == "binary") {
    if (data_offset + data > file_size) {
      throw Error(path + ": PCD data truncated: " + std::to_string(layout.points) +
                  " points need " + std::to_string(data) + " bytes, the file holds " +
                  std::to_string(file_size - std::min(file_size, data_offset)));
    }
  } else if (layout.encoding == "binary_compressed") {
    uint32_t sizes[2] = {0, 0};
    in.seekg(static_cast<std::streamoff>(data_offset));
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in || data_offset + 8 + sizes[0] > file_size) {
      throw Error(path + ": PCD compressed data truncated");
    }
    if (sizes[1] != data) throw Error(path + ": PCD compressed data does not match the header");
  } else if (layout.encoding == "ascii") {
    // PCL's ascii reader turns a malformed number into a silent value, so
    // every data line is checked: the right number of tokens, all numbers.
    int64_t values_per_point = 0;
    for (const auto& c : counts) values_per_point += ParseCount(path, "COUNT", c);
    int64_t rows = 0;
    int number = header_lines;
    while (std::getline(in, line)) {
      ++number;
      std::istringstream words(line);
      std::string word;
      int64_t tokens = 0;
      while (words >> word) {
        char* end = nullptr;
        std::strtod(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0') {
          throw Error(path + ":" + std::to_string(number) + ": '" + word.substr(0, 40) +
                      "' is not a number");
        }
        ++tokens;
      }
      if (tokens == 0) continue;
      if (tokens != values_per_point) {
        throw Error(path + ":" + std::to_string(number) + ": " + std::to_string(tokens) +
                    " values, the header declares " + std::to_string(values_per_point));
      }
      ++rows;
    }
    if (rows != layout.points) {
      throw Error(path + ": PCD data truncated: " + std::to_string(rows) + " of " +
                  std::to_string(layout.points) + " points present");
    }
  } else {
    throw Error(path + ": PCD header: unknown DATA encoding '" + layout.encoding + "'");
  }
  return layout;
}

}  // namespace

PcdPoints::PcdPoints(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (file_size == 0) throw Error(path + ": empty file");
  const PcdLayout layout = CheckPcdFile(path, file_size);
  summary_.points_in_file = layout.points;
  summary_.encoding = layout.encoding;
  summary_.file_bytes = file_size;
  summary_.fields = layout.fields;
  const bool floats = layout.xyz_type[0] != 0 && layout.xyz_type[1] != 0 && layout.xyz_type[2] != 0;
  if (layout.encoding == "binary" && floats) {
    mapped_ = std::make_unique<MappedFile>(path);
    if (!mapped_->ok()) throw Error(path + ": cannot read the file");
    data_offset_ = layout.data_offset;
    step_ = layout.step;
    for (int a = 0; a < 3; ++a) {
      xyz_offset_[a] = layout.xyz_offset[a];
      xyz_type_[a] = layout.xyz_type[a];
    }
    summary_.skipped_points = VisitMapped([](const Eigen::Vector3d&) {});
    return;
  }
  ReadThroughPcl();
}

void PcdPoints::ReadThroughPcl() {
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  // PCL reports its own problems on the console; eva reports one clear message.
  const pcl::console::VERBOSITY_LEVEL old_level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int status = -1;
  try {
    status = reader.read(path_, cloud);
  } catch (const std::exception& e) {
    pcl::console::setVerbosityLevel(old_level);
    throw Error(path_ + ": not a readable PCD file (" + e.what() + ")");
  }
  pcl::console::setVerbosityLevel(old_level);
  if (status < 0) {
    throw Error(path_ + ": not a readable PCD file (bad header, or data truncated or corrupt)");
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
      throw Error(path_ + ": PCD has no '" + std::string(1, "xyz"[a]) +
                  "' field (fields: " + names + ")");
    }
    const size_t size = ScalarSize(xyz[a]->datatype);
    if (size == 0 || xyz[a]->offset + size > cloud.point_step) {
      throw Error(path_ + ": PCD field '" + xyz[a]->name + "' has an unsupported type or offset");
    }
  }
  const int64_t n = static_cast<int64_t>(cloud.width) * cloud.height;
  if (static_cast<uint64_t>(n) * cloud.point_step > cloud.data.size()) {
    throw Error(path_ + ": PCD declares " + std::to_string(n) + " points but holds data for fewer");
  }
  points_.reserve(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t* base = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = ReadScalar(base + xyz[a]->offset, xyz[a]->datatype);
    if (!p.allFinite()) {
      ++summary_.skipped_points;
      continue;
    }
    points_.push_back(p);
  }
  summary_.points_in_file = n;
  summary_.fields = names;
}

std::vector<Eigen::Vector3d> ReadPcdPoints(const std::string& path, PcdReadSummary* summary) {
  PcdPoints pcd(path);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<size_t>(pcd.summary().points_in_file - pcd.summary().skipped_points));
  pcd.ForEach([&](const Eigen::Vector3d& p) { points.push_back(p); });
  if (summary != nullptr) *summary = pcd.summary();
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
