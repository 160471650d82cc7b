#include "eva/map/esdf_interpolator.h"

#include <gtest/gtest.h>

#include <random>

#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

// A field sampled from f at the voxel centres.
template <typename F>
Esdf SampledField(const GridSpec& spec, F f) {
  std::vector<float> values(spec.NumVoxels());
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
    values[i] = static_cast<float>(f(spec.Centre(spec.VoxelOfIndex(i))));
  }
  return Esdf::FromValues(spec, std::move(values));
}

GridSpec TestSpec() { return GridSpec::FromBounds({-1.0, 0.5, 0.0}, {1.0, 2.1, 1.2}, 0.1); }

// Random points at least `margin` metres inside the grid.
std::vector<Eigen::Vector3d> RandomPoints(const GridSpec& spec, double margin, int n,
                                          uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      std::uniform_real_distribution<double> u(spec.origin_m[a] + margin,
                                               spec.MaxCorner()[a] - margin);
      p[a] = u(rng);
    }
    points.push_back(p);
  }
  return points;
}

Esdf ForestField() {
  const OccupancyGrid grid = test::RandomGrid({20, 16, 12}, 0.1, 0.01, 3);
  return Esdf::Compute(grid);
}

TEST(EsdfInterpolatorTest, ExactOnVoxelCentres) {
  const Esdf esdf = ForestField();
  for (Interpolation kind : {Interpolation::kTricubic, Interpolation::kTrilinear}) {
    const EsdfInterpolator interp(esdf, kind);
    for (int64_t i = 0; i < esdf.spec().NumVoxels(); i += 7) {
      const Eigen::Vector3d c = esdf.spec().Centre(esdf.spec().VoxelOfIndex(i));
      ASSERT_NEAR(interp.Distance(c), esdf.At(i), 1e-6) << "voxel " << i;
    }
  }
}

// The tricubic value, gradient and Hessian are the Catmull-Rom tensor-product
// sums over the 4 x 4 x 4 samples around the point, written out here from the
// basis matrix (w_i(t) = sum_k t^k M_ki and its derivatives in t), on a
// field with obstacles, at random points away from the border.
TEST(EsdfInterpolatorTest, TricubicIsTheCatmullRomTensorProductSum) {
  const Esdf esdf = ForestField();
  const GridSpec& spec = esdf.spec();
  const EsdfInterpolator interp(esdf, Interpolation::kTricubic);
  const double m[4][4] = {
      {0, 1, 0, 0}, {-0.5, 0, 0.5, 0}, {1, -2.5, 2, -0.5}, {-0.5, 1.5, -1.5, 0.5}};
  // weights[order][i] at t: order 0 the weight, 1 and 2 its derivatives.
  const auto weights = [&](double t, double out[3][4]) {
    for (int i = 0; i < 4; ++i) {
      out[0][i] = m[0][i] + t * m[1][i] + t * t * m[2][i] + t * t * t * m[3][i];
      out[1][i] = m[1][i] + 2 * t * m[2][i] + 3 * t * t * m[3][i];
      out[2][i] = 2 * m[2][i] + 6 * t * m[3][i];
    }
  };
  for (const Eigen::Vector3d& p : RandomPoints(spec, 0.25, 300, 21)) {
    const Eigen::Vector3d u =
        (p - spec.origin_m) / spec.resolution_m - Eigen::Vector3d::Constant(0.5);
    const Eigen::Vector3i cell = u.array().floor().cast<int>();
    double w[3][3][4];  // [axis][order][i]
    for (int a = 0; a < 3; ++a) weights(u[a] - cell[a], w[a]);
    // orders[d] = derivative orders along x, y, z of one quantity.
    const auto sum = [&](int ox, int oy, int oz) {
      double total = 0;
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            const Eigen::Vector3i v = cell + Eigen::Vector3i(i - 1, j - 1, k - 1);
            total += w[0][ox][i] * w[1][oy][j] * w[2][oz][k] * esdf.At(v);
          }
      return total;
    };
    const DistanceSample s = interp.Evaluate(p);
    const double inv = 1.0 / spec.resolution_m;
    ASSERT_NEAR(s.distance_m, sum(0, 0, 0), 1e-9);
    ASSERT_NEAR(s.gradient.x(), sum(1, 0, 0) * inv, 1e-8);
    ASSERT_NEAR(s.gradient.y(), sum(0, 1, 0) * inv, 1e-8);
    ASSERT_NEAR(s.gradient.z(), sum(0, 0, 1) * inv, 1e-8);
    ASSERT_NEAR(s.hessian(0, 0), sum(2, 0, 0) * inv * inv, 1e-6);
    ASSERT_NEAR(s.hessian(1, 1), sum(0, 2, 0) * inv * inv, 1e-6);
    ASSERT_NEAR(s.hessian(2, 2), sum(0, 0, 2) * inv * inv, 1e-6);
    ASSERT_NEAR(s.hessian(0, 1), sum(1, 1, 0) * inv * inv, 1e-6);
    ASSERT_NEAR(s.hessian(0, 2), sum(1, 0, 1) * inv * inv, 1e-6);
    ASSERT_NEAR(s.hessian(1, 2), sum(0, 1, 1) * inv * inv, 1e-6);
    ASSERT_EQ(interp.Distance(p), s.distance_m);  // The value-only pass: the same sums.
  }
}

TEST(EsdfInterpolatorTest, TricubicReproducesQuadraticFieldsWithTheirDerivatives) {
  // Catmull-Rom reproduces polynomials of degree 2: value, gradient and the
  // full Hessian of a quadratic are exact away from the border.
  const GridSpec spec = TestSpec();
  Eigen::Matrix3d a;
  a << 0.7, 0.2, -0.3, 0.2, -0.4, 0.1, -0.3, 0.1, 0.9;
  const Eigen::Vector3d b(0.3, -0.5, 0.8);
  const auto f = [&](const Eigen::Vector3d& p) { return 0.5 * p.dot(a * p) + b.dot(p) + 0.25; };
  const Esdf esdf = SampledField(spec, f);
  const EsdfInterpolator interp(esdf);
  for (const auto& p : RandomPoints(spec, 0.25, 200, 5)) {
    const DistanceSample s = interp.Evaluate(p);
    EXPECT_TRUE(s.in_bounds);
    EXPECT_NEAR(s.distance_m, f(p), 2e-6);
    EXPECT_LT((s.gradient - (a * p + b)).norm(), 2e-5);
    EXPECT_LT((s.hessian - a).norm(), 5e-4);
  }
}

TEST(EsdfInterpolatorTest, GradientAndHessianMatchFiniteDifferences) {
  const Esdf esdf = ForestField();
  const double h = 1e-5;
  for (Interpolation kind : {Interpolation::kTricubic, Interpolation::kTrilinear}) {
    const EsdfInterpolator interp(esdf, kind);
    for (const auto& p : RandomPoints(esdf.spec(), 0.2, 300, 7)) {
      const DistanceSample s = interp.Evaluate(p);
      EXPECT_TRUE(s.hessian.isApprox(s.hessian.transpose()));
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
        const DistanceSample plus = interp.Evaluate(p + e), minus = interp.Evaluate(p - e);
        const double fd_gradient = (plus.distance_m - minus.distance_m) / (2 * h);
        EXPECT_NEAR(s.gradient[a], fd_gradient, 1e-4) << "at " << p.transpose() << " axis " << a;
        const Eigen::Vector3d fd_hessian_col = (plus.gradient - minus.gradient) / (2 * h);
        EXPECT_LT((s.hessian.col(a) - fd_hessian_col).norm(), 1e-2 * (1 + s.hessian.norm()))
            << "at " << p.transpose() << " axis " << a;
      }
    }
  }
}

TEST(EsdfInterpolatorTest, TricubicGradientIsContinuousAcrossCellPlanesTrilinearIsNot) {
  const Esdf esdf = ForestField();
  const EsdfInterpolator cubic(esdf, Interpolation::kTricubic);
  const EsdfInterpolator linear(esdf, Interpolation::kTrilinear);
  double cubic_jump = 0.0, linear_jump = 0.0;
  for (const auto& p0 : RandomPoints(esdf.spec(), 0.3, 200, 9)) {
    // Move p onto the plane of voxel centres along x, then step across it.
    Eigen::Vector3d p = p0;
    const double res = esdf.spec().resolution_m;
    const double u = (p.x() - esdf.spec().origin_m.x()) / res - 0.5;
    p.x() = esdf.spec().origin_m.x() + (std::round(u) + 0.5) * res;
    const Eigen::Vector3d e(1e-7, 0, 0);
    cubic_jump = std::max(cubic_jump,
                          (cubic.Evaluate(p + e).gradient - cubic.Evaluate(p - e).gradient).norm());
    linear_jump = std::max(
        linear_jump, (linear.Evaluate(p + e).gradient - linear.Evaluate(p - e).gradient).norm());
  }
  EXPECT_LT(cubic_jump, 1e-4);
  EXPECT_GT(linear_jump, 0.1);  // The check above can tell a jump when there is one.
}

// Derivatives only below a distance: the value is bit-identical to the full
// evaluation everywhere (Distance() too), gradient and Hessian identical below
// the limit and zero at or beyond it; inside and outside the grid.
TEST(EsdfInterpolatorTest, DerivativesOnlyBelowALimitKeepTheValueExactly) {
  const OccupancyGrid grid = test::RandomGrid({24, 18, 12}, 0.1, 0.01, 5);
  const Esdf esdf = Esdf::Compute(grid);
  for (Interpolation kind : {Interpolation::kTricubic, Interpolation::kTrilinear,
                             Interpolation::kTrilinearDiagonalHessian}) {
    SCOPED_TRACE(InterpolationName(kind));
    const EsdfInterpolator field(esdf, kind);
    const double limit = 0.3;
    int below = 0, beyond = 0;
    for (const Eigen::Vector3d& p : RandomPoints(grid.spec(), -0.3, 2000, 8)) {
      const DistanceSample full = field.Evaluate(p);
      const DistanceSample cut = field.Evaluate(p, limit);
      ASSERT_EQ(cut.distance_m, full.distance_m);
      ASSERT_EQ(field.Distance(p), full.distance_m);
      ASSERT_EQ(cut.in_bounds, full.in_bounds);
      if (full.distance_m < limit) {
        ++below;
        ASSERT_EQ(cut.gradient, full.gradient);
        ASSERT_EQ(cut.hessian, full.hessian);
      } else {
        ++beyond;
        ASSERT_EQ(cut.gradient, Eigen::Vector3d::Zero());
        ASSERT_EQ(cut.hessian, Eigen::Matrix3d::Zero());
      }
    }
    EXPECT_GT(below, 200);
    EXPECT_GT(beyond, 200);
  }
}

// EvaluateMany against Evaluate, to the bit: points inside, on the border
// and outside the grid (and NaN), in batches of every size around the group
// of four, at limits that take the value-only pass, the full pass, or both
// within one group. On a distance field the first corner's sample nearly
// always predicts which pass a point needs; on a field of random values
// (which is no distance field) it often does not, which exercises the value
// pass followed by the full pass for some points of a group and not others.
TEST(EsdfInterpolatorTest, ManyPointsAtOnceAreEvaluatesToTheBit) {
  const OccupancyGrid grid = test::RandomGrid({24, 18, 12}, 0.1, 0.01, 5);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  const Esdf fields[] = {
      Esdf::Compute(grid),
      SampledField(grid.spec(), [&](const Eigen::Vector3d&) { return value(rng); })};
  std::vector<Eigen::Vector3d> points = RandomPoints(grid.spec(), -0.3, 3000, 9);
  points[7] = Eigen::Vector3d(std::nan(""), 1.0, 0.5);
  points[100] = grid.spec().origin_m;
  points[101] = grid.spec().MaxCorner();
  for (const Esdf& esdf : fields) {
    for (Interpolation kind : {Interpolation::kTricubic, Interpolation::kTrilinear,
                               Interpolation::kTrilinearDiagonalHessian}) {
      SCOPED_TRACE(InterpolationName(kind));
      const EsdfInterpolator field(esdf, kind);
      for (double limit : {HUGE_VAL, 0.25, 0.5, -HUGE_VAL}) {
        SCOPED_TRACE(limit);
        int with_derivatives = 0, without = 0;
        size_t first = 0;
        for (int count = 0; first + count <= points.size();
             first += count, count = (count + 1) % 10) {
          std::vector<DistanceSample> many(count);
          field.EvaluateMany(points.data() + first, count, limit, many.data());
          for (int i = 0; i < count; ++i) {
            const DistanceSample one = field.Evaluate(points[first + i], limit);
            ASSERT_EQ(many[i].distance_m, one.distance_m);
            ASSERT_EQ(many[i].gradient, one.gradient);
            ASSERT_EQ(many[i].hessian, one.hessian);
            ASSERT_EQ(many[i].in_bounds, one.in_bounds);
            (one.gradient.isZero() ? without : with_derivatives) += 1;
          }
        }
        if (limit == 0.25) {
          EXPECT_GT(with_derivatives, 200);
          EXPECT_GT(without, 200);
        }
      }
    }
  }
}

TEST(EsdfInterpolatorTest, OutsideTheGridProjectsOntoTheNearestCentre) {
  const Esdf esdf = ForestField();
  const GridSpec& spec = esdf.spec();
  const EsdfInterpolator interp(esdf);
  const Eigen::Vector3d inside = spec.Centre(Eigen::Vector3i(0, 5, 6));
  const Eigen::Vector3d outside = inside - Eigen::Vector3d(3.0, 0, 0);
  const DistanceSample s = interp.Evaluate(outside);
  EXPECT_FALSE(s.in_bounds);
  EXPECT_NEAR(s.distance_m, esdf.At(Eigen::Vector3i(0, 5, 6)), 1e-6);
  EXPECT_EQ(s.gradient.x(), 0.0);
  EXPECT_EQ(s.hessian.row(0).norm(), 0.0);
  EXPECT_TRUE(interp.Evaluate(inside).in_bounds);
  const DistanceSample nan = interp.Evaluate(Eigen::Vector3d(std::nan(""), 1.0, 0.5));
  EXPECT_TRUE(std::isfinite(nan.distance_m));
  EXPECT_FALSE(nan.in_bounds);
}

// The released code's "Hessian" (kTrilinearDiagonalHessian): second
// differences of the voxel values, so exact on a quadratic field: f = 3 x^2
// - 2 y^2 + 0.5 z^2 + x y gives the diagonal (6, -4, 1) at every point away
// from the border, and no mixed terms; distance and gradient are the
// trilinear ones.
TEST(EsdfInterpolatorTest, TheReleasedCodesDiagonalHessianOnAQuadraticField) {
  const GridSpec spec = TestSpec();
  const Esdf esdf = SampledField(spec, [](const Eigen::Vector3d& p) {
    return 3.0 * p.x() * p.x() - 2.0 * p.y() * p.y() + 0.5 * p.z() * p.z() + p.x() * p.y();
  });
  const EsdfInterpolator fd(esdf, Interpolation::kTrilinearDiagonalHessian);
  const EsdfInterpolator trilinear(esdf, Interpolation::kTrilinear);
  for (const Eigen::Vector3d& p : RandomPoints(spec, 0.35, 200, 11)) {
    const DistanceSample s = fd.Evaluate(p), t = trilinear.Evaluate(p);
    EXPECT_NEAR(s.hessian(0, 0), 6.0, 1e-3) << p.transpose();
    EXPECT_NEAR(s.hessian(1, 1), -4.0, 1e-3) << p.transpose();
    EXPECT_NEAR(s.hessian(2, 2), 1.0, 1e-3) << p.transpose();
    EXPECT_EQ(s.hessian(0, 1), 0.0);
    EXPECT_EQ(s.hessian(1, 2), 0.0);
    EXPECT_EQ(s.distance_m, t.distance_m);
    EXPECT_EQ(s.gradient, t.gradient);
  }
  EXPECT_EQ(InterpolationName(ParseInterpolation("trilinear-fd")), "trilinear-fd");
}

// The same Hessian on an irregular field, against its definition written
// out from the voxel values: along each axis, the second difference at
// indices i, i + 1, i + 2 (clamped to the grid) at each of the cell's four
// corners across the other two axes, interpolated bilinearly there. Points
// fill the whole grid, its last cells (where i + 2 is clamped) included.
TEST(EsdfInterpolatorTest, TheReleasedCodesDiagonalHessianIsItsDefinition) {
  const Esdf esdf = ForestField();
  const GridSpec& spec = esdf.spec();
  const EsdfInterpolator fd(esdf, Interpolation::kTrilinearDiagonalHessian);
  const double h = spec.resolution_m;
  for (const Eigen::Vector3d& p : RandomPoints(spec, 0.5 * h, 500, 13)) {
    Eigen::Vector3i cell;
    Eigen::Vector3d t;
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - spec.origin_m[a]) / h - 0.5;
      cell[a] = std::min(static_cast<int>(std::floor(u)), spec.dims[a] - 2);
      t[a] = u - cell[a];
    }
    const auto value = [&](Eigen::Vector3i v) {
      for (int a = 0; a < 3; ++a) v[a] = std::min(v[a], spec.dims[a] - 1);
      return static_cast<double>(esdf.At(v));
    };
    Eigen::Vector3d expected;
    for (int axis = 0; axis < 3; ++axis) {
      const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;  // The other two axes.
      double corner[2][2];
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          Eigen::Vector3i v = cell;
          v[o1] += a;
          v[o2] += b;
          const Eigen::Vector3i step = Eigen::Vector3i::Unit(axis);
          corner[a][b] = value(v + 2 * step) - 2.0 * value(v + step) + value(v);
        }
      }
      const double along_o1_low = corner[0][0] + (corner[1][0] - corner[0][0]) * t[o1];
      const double along_o1_high = corner[0][1] + (corner[1][1] - corner[0][1]) * t[o1];
      expected[axis] = (along_o1_low + (along_o1_high - along_o1_low) * t[o2]) / (h * h);
    }
    const Eigen::Matrix3d hessian = fd.Evaluate(p).hessian;
    EXPECT_LT((hessian.diagonal() - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.norm()))
        << p.transpose() << ": " << hessian.diagonal().transpose() << " vs "
        << expected.transpose();
    EXPECT_EQ(hessian(0, 1), 0.0);
    EXPECT_EQ(hessian(0, 2), 0.0);
    EXPECT_EQ(hessian(1, 2), 0.0);
  }
}

}  // namespace
}  // namespace eva
