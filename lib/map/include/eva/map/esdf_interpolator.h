// EsdfInterpolator: continuous distance, gradient and Hessian of an Esdf.
//
// kTricubic (default): the tensor product of Catmull-Rom cubic kernels over the
// 4 x 4 x 4 voxel centres around the query. It reproduces the voxel values at
// the centres, is C1 (distance and gradient continuous everywhere; the Hessian
// is piecewise polynomial and may jump across the planes of voxel centres), and
// returns the exact derivatives of the interpolant: the full Hessian that the
// EASA term's derivative needs. Reproduces quadratic fields exactly away from
// the border.
//
// kTrilinear: the 8-centre trilinear interpolant used by the original EVA
// planner. C0 only: its gradient jumps across the planes of voxel centres. Its
// returned Hessian is the exact Hessian of the trilinear interpolant: the
// diagonal is zero, only the mixed terms are non-zero (the original code's
// "diagonal Hessian" is a finite difference of gradients, not a derivative).
//
// kTrilinearDiagonalHessian: the original planner's field as its MPCC sees it
// (notes on the released code, section 4.4): the trilinear distance and
// gradient, and a diagonal "Hessian" from the trilinear gradients at the
// cell's eight voxel centres, differenced across the cell: H_xx is the
// second difference f(i+2) - 2 f(i+1) + f(i) over res^2 at the cell's +x
// corners, bilinearly weighted in y and z (likewise for y and z); the mixed
// terms are zero. (The released code picks its stencil by the rounding of
// floor() at each voxel centre, so some of its second differences are
// shifted by a voxel or zero; eva always takes this one.)
//
// Outside the grid (and in the half-voxel border beyond the outermost centres)
// the query is projected onto the box of voxel centres: the field is extended
// constant along each axis on which the point lies outside, and the gradient
// and Hessian components along those axes are zero. `in_bounds` reports
// whether the point lies inside the grid's box. Never returns NaN.
//
// Units: positions m in the grid's world frame; distance m, gradient
// unitless, Hessian 1/m. Ownership: holds a reference to the Esdf, which must
// outlive it. The field may change between queries (sensing updates the
// Esdf in place; the interpolator keeps no copy, so it always reads the
// current values). Thread-safety: Evaluate and Distance are const and keep
// no state, so any number of threads may query one interpolator while no
// thread updates the Esdf. Cost (esdf_bench, README): a tricubic query with
// the Hessian along a path 62-172 ns on this project's 2-core AVX2 VM, the
// value alone 38-80 ns, as the VM's speed varied from day to day.
#pragma once

#include <Eigen/Core>

#include "eva/map/esdf.h"

namespace eva {

enum class Interpolation { kTricubic, kTrilinear, kTrilinearDiagonalHessian };

// Parses "tricubic", "trilinear" or "trilinear-fd"; throws eva::Error
// otherwise.
Interpolation ParseInterpolation(const std::string& name);
std::string InterpolationName(Interpolation interpolation);

struct DistanceSample {
  double distance_m = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // d distance / d p (unitless).
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();   // d2 distance / d p2 (1/m).
  bool in_bounds = false;
};

class EsdfInterpolator {
 public:
  explicit EsdfInterpolator(const Esdf& esdf,
                            Interpolation interpolation = Interpolation::kTricubic)
      : esdf_(&esdf), interpolation_(interpolation) {}

  DistanceSample Evaluate(const Eigen::Vector3d& p_m) const;
  // The same value, with the gradient and Hessian only where the value is
  // below `derivatives_below_m` (zero beyond it): for costs that vanish
  // beyond a distance, which need no derivatives there. The tricubic value
  // alone is about a third of the arithmetic of all ten quantities.
  DistanceSample Evaluate(const Eigen::Vector3d& p_m, double derivatives_below_m) const;
  // The value alone.
  double Distance(const Eigen::Vector3d& p_m) const;
  // samples[i] = Evaluate(points_m[i], derivatives_below_m) for i < count,
  // to the bit, for a batch of points (a planning horizon's): the queries
  // run four at a time side by side in AVX2 registers, two in SSE ones
  // (esdf_bench, per point: tricubic 1.4-1.7x, trilinear with the diagonal
  // Hessian about 1.5x the speed of one at a time).
  void EvaluateMany(const Eigen::Vector3d* points_m, int count, double derivatives_below_m,
                    DistanceSample* samples) const;

  Interpolation interpolation() const { return interpolation_; }
  const Esdf& esdf() const { return *esdf_; }

 private:
  // At u, in voxel-centre units, already projected onto the grid's centres;
  // derivatives only below derivatives_below_m.
  DistanceSample EvaluateTricubic(const Eigen::Vector3d& u, double derivatives_below_m) const;
  DistanceSample EvaluateTrilinear(const Eigen::Vector3d& u, double derivatives_below_m) const;

  const Esdf* esdf_;
  Interpolation interpolation_;
};

}  // namespace eva
