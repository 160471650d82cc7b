// Esdf: the exact signed Euclidean distance field of an OccupancyGrid.
//
// Value at each voxel centre, in metres:
//   free voxel:      +(distance from its centre to the nearest occupied centre) - res/2
//   occupied voxel:  -((distance from its centre to the nearest free centre) - res/2)
// The half-voxel offset puts the zero level on the faces between free and
// occupied voxels, so the field has unit slope across a surface (the
// centre-to-centre distance alone would jump by 2 res there). Distances are
// exact Euclidean (separable transform of Felzenszwalb & Huttenlocher), not
// chamfer or quasi-Euclidean approximations.
//
// When the grid (or the box being recomputed) holds no occupied voxel, every
// value is +far_distance_m(); with no free voxel, -far_distance_m(). The far
// distance is the grid's diagonal plus a voxel: longer than any real one.
//
// Values are stored as float (4 bytes per voxel). Continuous queries with
// gradient and Hessian: see esdf_interpolator.h.
#pragma once

#include <string>
#include <vector>

#include "eva/map/grid_spec.h"
#include "eva/map/occupancy_grid.h"

namespace eva {

struct EsdfSummary {
  int64_t voxels = 0;           // Voxels computed (the whole grid or the box).
  int64_t occupied_voxels = 0;  // Occupied voxels among them.
  double build_ms = 0.0;        // Wall time of the transform.
  float min_distance_m = 0.0f;  // Over the voxels computed.
  float max_distance_m = 0.0f;
};

class Esdf {
 public:
  Esdf() = default;

  // The field of the whole grid.
  static Esdf Compute(const OccupancyGrid& grid, EsdfSummary* summary = nullptr);

  // A field with the given values at the voxel centres (x fastest), e.g. a
  // field computed elsewhere or an analytic one. Throws eva::Error when the
  // count does not match the grid or a value is not finite.
  static Esdf FromValues(const GridSpec& spec, std::vector<float> values);

  // Recomputes the voxels in the box [lo, hi) (voxel indices, clipped to the
  // grid) from the occupancy inside that box only, as a local map update
  // does; voxels outside the box keep their values. `grid` must have the spec
  // this field was computed for (throws eva::Error otherwise).
  void RecomputeBox(const OccupancyGrid& grid, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                    EsdfSummary* summary = nullptr);

  // After obstacles were added to `grid` inside the box [changed_lo,
  // changed_hi) (and nowhere else; nothing removed), as a local map update
  // does: makes the field exact at every free voxel whose distance is below
  // radius_m (farther ones stay at least radius_m). A free voxel's new
  // distance is the minimum of its old one (exact below radius_m) and its
  // distance to the obstacles of the changed box, which one transform of the
  // changed box grown by radius_m gives; its cost is about one pass over that
  // box when the change is thin (a sensing step's), and it follows the change
  // (distance_transform.h). Occupied voxels: newly occupied ones get their
  // depth, exact below radius_m, from a transform of the changed box grown
  // only as far as that needs (1 voxel first, doubling); older obstacle
  // voxels in that box get it where the box resolves it exactly, the others
  // keep theirs. Values that are not exact depend on the order of the
  // updates. `scratch`, when given, is the transform's buffer, kept between
  // updates so that repeated updates do not fault in fresh memory each time.
  void UpdateAfterAddingObstacles(const OccupancyGrid& grid, const Eigen::Vector3i& changed_lo,
                                  const Eigen::Vector3i& changed_hi, double radius_m,
                                  EsdfSummary* summary = nullptr,
                                  std::vector<float>* scratch = nullptr);
  // After any change of `grid` (obstacles added or removed) inside the box
  // [changed_lo, changed_hi): makes the field exact at every voxel whose
  // distance (of either sign) is below radius_m, and at least radius_m in
  // magnitude elsewhere, from one transform of the box grown by twice
  // radius_m (every voxel within radius_m of the change is rewritten from
  // it). Dearer than UpdateAfterAddingObstacles, which cannot remove
  // obstacles. `scratch` as there.
  void UpdateAfterChange(const OccupancyGrid& grid, const Eigen::Vector3i& changed_lo,
                         const Eigen::Vector3i& changed_hi, double radius_m,
                         EsdfSummary* summary = nullptr, std::vector<float>* scratch = nullptr);
  // Moves the field with a window over the world: `grid` is the window's
  // occupancy after it moved by `offset` voxels (OccupancyGrid::Shift, the
  // entering voxels filled), on this field's grid so moved. Voxels still
  // covered keep their values; the field is then exact below radius_m at
  // every voxel whose nearest voxel of the other kind lies in the window
  // (the entering voxels and those within radius_m of them, from one
  // transform per entering slab grown by radius_m, combined with the kept
  // values by minimum, depths by maximum; a slab whose grown box holds one
  // kind only changes nothing and costs a scan of its cells), and at least
  // radius_m elsewhere. Values kept may still count obstacles that left the
  // window: they are distances to the world's obstacles then. Throws
  // eva::Error when `grid` is not on the moved grid. `scratch` as for the
  // updates above. With `clamped` (a field kept by ClampTo(radius_m)), the
  // entering voxels and every value written are clamped to +-radius_m too.
  void ShiftWindow(const OccupancyGrid& grid, const Eigen::Vector3i& offset, double radius_m,
                   EsdfSummary* summary = nullptr, std::vector<float>* scratch = nullptr,
                   bool clamped = false);
  // Every value clamped to [-limit_m, limit_m]: the field of distances up to
  // limit_m, continuous where the values beyond are not kept exact (a
  // window's: far values next to exact ones make a step that interpolation
  // overshoots).
  void ClampTo(double limit_m);
  const GridSpec& spec() const { return spec_; }
  const std::vector<float>& values() const { return values_; }
  float At(const Eigen::Vector3i& v) const { return values_[spec_.Index(v)]; }
  float At(int64_t index) const { return values_[index]; }
  double far_distance_m() const { return far_distance_m_; }
  // The far distance of a grid: its diagonal plus a voxel (the value of every
  // voxel of a grid without obstacles).
  static float FarDistance(const GridSpec& spec) {
    return static_cast<float>((spec.dims.cast<double>().norm() + 1.0) * spec.resolution_m);
  }

 private:
  explicit Esdf(const GridSpec& spec);
  // Throws eva::Error when `grid` does not have this field's spec.
  void CheckGrid(const OccupancyGrid& grid) const;
  // The voxels an update looks beyond its change, for radius_m (throws
  // eva::Error when it is negative or not finite).
  int UpdatePad(double radius_m) const;
  // [lo_in, hi_in) grown by `by` voxels on every side, clipped to the grid.
  void GrownBox(const Eigen::Vector3i& lo_in, const Eigen::Vector3i& hi_in, int by,
                Eigen::Vector3i* lo, Eigen::Vector3i* hi) const;
  GridSpec spec_;
  std::vector<float> values_;
  double far_distance_m_ = 0.0;
};

}  // namespace eva
