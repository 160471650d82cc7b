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
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "eva/common/mapped_file.h"

namespace eva {

struct PcdReadSummary {
  int64_t points_in_file = 0;  // width * height as declared.
  int64_t skipped_points = 0;  // Non-finite points.
  std::string encoding;        // "ascii", "binary" or "binary_compressed".
  std::string fields;          // Field names, space separated (read through PCL).
  uint64_t file_bytes = 0;
};

// The points of a PCD file, to visit once or more without holding them: a
// binary file with float or double x, y and z is read in place through a
// memory map (its points cost the file's pages, which the kernel reclaims,
// not copies: a map of 20 million points loads in the file's size), others
// through PCL into memory. Checked and counted (non-finite points skipped)
// at construction; throws eva::Error as ReadPcdPoints.
class PcdPoints {
 public:
  explicit PcdPoints(const std::string& path);
  const PcdReadSummary& summary() const { return summary_; }
  // Calls visit(p) for every finite point, in the file's order.
  template <typename Visit>
  void ForEach(Visit&& visit) const;

 private:
  void ReadThroughPcl();
  // Visits the finite points of a mapped file; returns how many it skipped.
  template <typename Visit>
  int64_t VisitMapped(Visit&& visit) const;
  double Scalar(const uint8_t* p, int axis) const {
    if (xyz_type_[axis] == kFloat32) {
      float v;
      std::memcpy(&v, p + xyz_offset_[axis], 4);
      return v;
    }
    double v;
    std::memcpy(&v, p + xyz_offset_[axis], 8);
    return v;
  }
  static constexpr uint8_t kFloat32 = 7;  // PCL's PCLPointField::FLOAT32.

  std::string path_;
  PcdReadSummary summary_;
  std::unique_ptr<MappedFile> mapped_;  // Binary files, read in place.
  uint64_t data_offset_ = 0;
  int64_t step_ = 0;
  int64_t xyz_offset_[3] = {0, 0, 0};
  uint8_t xyz_type_[3] = {0, 0, 0};
  std::vector<Eigen::Vector3d> points_;  // Others, read through PCL.
};

template <typename Visit>
void PcdPoints::ForEach(Visit&& visit) const {
  if (mapped_) {
    VisitMapped(visit);
    return;
  }
  for (const Eigen::Vector3d& p : points_) visit(p);
}

template <typename Visit>
int64_t PcdPoints::VisitMapped(Visit&& visit) const {
  const uint8_t* data = reinterpret_cast<const uint8_t*>(mapped_->bytes().data()) + data_offset_;
  int64_t skipped = 0;
  for (int64_t i = 0; i < summary_.points_in_file; ++i) {
    const uint8_t* point = data + i * step_;
    const Eigen::Vector3d p(Scalar(point, 0), Scalar(point, 1), Scalar(point, 2));
    if (p.allFinite()) {
      visit(p);
    } else {
      ++skipped;
    }
  }
  return skipped;
}

// All the finite points of a PCD file (PcdPoints, into a vector).
std::vector<Eigen::Vector3d> ReadPcdPoints(const std::string& path, PcdReadSummary* summary);

void WritePcdPoints(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                    bool overwrite);

}  // namespace eva
