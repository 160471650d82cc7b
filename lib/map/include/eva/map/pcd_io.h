// Reading and writing PCD point clouds (PCL's format) as obstacle points.
//
// ReadPcdPoints accepts ascii, binary and binary_compressed files with any
// point type that has x, y and z fields (float or double, of any other fields
// alongside: normals, intensity, rgb...). Points with a NaN or infinite
// coordinate are skipped and counted. Throws eva::Error naming the file for a
// missing, truncated or corrupt file or one without x/y/z fields.
//
// WritePcdPoints writes a binary PCD of x y z floats (atomically; an existing
// file is replaced only when `overwrite`).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace eva {

struct PcdReadSummary {
  int64_t points_in_file = 0;  // width * height as declared.
  int64_t skipped_points = 0;  // Non-finite points.
  std::string encoding;        // "ascii", "binary" or "binary_compressed".
  std::string fields;          // Field names, space separated.
};

std::vector<Eigen::Vector3d> ReadPcdPoints(const std::string& path, PcdReadSummary* summary);

void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                    bool overwrite);

}  // namespace eva
