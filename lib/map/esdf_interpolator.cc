#include "eva/map/esdf_interpolator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "eva/common/avx2_clone.h"
#include "eva/common/enum_names.h"
#include "eva/common/error.h"

namespace eva {
namespace {

// A vector of kLanes Scalars (GCC's vector extension): doubles for the
// layers or points side by side, ints for the points' cells.
template <typename Scalar, int kLanes>
struct VectorOf {
  typedef Scalar type __attribute__((vector_size(sizeof(Scalar) * kLanes)));
};
template <int kLanes>
using Doubles = typename VectorOf<double, kLanes>::type;

// The points a T holds: 1 for a double, else one per lane.
template <typename T>
constexpr int kLanesOf = sizeof(T) / sizeof(double);

// Position u along an axis of n centres, in voxel-centre units (u = 0 at the
// first centre; a double, or a vector of points' positions, lane by lane by
// the same operations), split into a cell index (returned: an int, or a
// vector of ints) and a fraction *t in [0, 1]. u >= 0 (OntoCentres clamps
// it onto the grid), so truncation is its floor (and needs no call to
// floor() on the baseline x86-64 instruction set).
template <typename T>
[[gnu::always_inline]] inline auto LocateAxis(const T& u, int n, T* t) {
  using Ints = std::conditional_t<kLanesOf<T> == 1, int, typename VectorOf<int, kLanesOf<T>>::type>;
  if (n <= 1) {
    *t = T{};
    return Ints{};
  }
  const Ints last = Ints{} + (n - 2);
  if constexpr (kLanesOf<T> == 1) {
    const Ints index = last < static_cast<Ints>(u) ? last : static_cast<Ints>(u);  // std::min's.
    *t = u - index;
    return index;
  } else {
    Ints index = __builtin_convertvector(u, Ints);
    index = last < index ? last : index;
    *t = u - __builtin_convertvector(index, T);
    return index;
  }
}

// Catmull-Rom weights for samples at offsets -1, 0, 1, 2 and, when asked
// for (AddDerivatives), their first and second derivatives with respect to t.
// T is double, or a vector of doubles (GCC's vector extension) holding the
// weights of several points side by side, each lane by the same operations.
template <typename T>
struct CubicWeightsOf {
  T t{};
  T w[4], dw[4], ddw[4];
};
using CubicWeights = CubicWeightsOf<double>;

template <typename T>
inline CubicWeightsOf<T> CatmullRom(T t) {
  const T t2 = t * t;
  const T t3 = t2 * t;
  CubicWeightsOf<T> k;
  k.t = t;
  k.w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  k.w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  k.w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  k.w[3] = 0.5 * (t3 - t2);
  return k;
}

template <typename T>
inline void AddDerivatives(CubicWeightsOf<T>* k) {
  const T t = k->t;
  const T t2 = t * t;
  k->dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
  k->dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  k->dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
  k->dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
  k->ddw[0] = -3.0 * t + 2.0;
  k->ddw[1] = 9.0 * t - 5.0;
  k->ddw[2] = -9.0 * t + 4.0;
  k->ddw[3] = 3.0 * t - 1.0;
}

// The 4 x 4 x 4 samples around u (voxel-centre units, on the grid) and their
// weights: offsets into the values along each axis (clamped at the border).
struct TricubicStencil {
  CubicWeights wx, wy, wz;
  int64_t ox[4], oy[4], oz[4];
};

// Offsets of the samples at cell - 1 .. cell + 2 along an axis of n samples
// spaced `stride` values apart, clamped to the grid.
inline void AxisOffsets(int cell, int n, int64_t stride, int64_t offsets[4]) {
  const int first = cell - 1;
  if (first >= 0 && first + 3 < n) {
    for (int a = 0; a < 4; ++a) offsets[a] = (first + a) * stride;
    return;
  }
  for (int a = 0; a < 4; ++a) offsets[a] = std::clamp(first + a, 0, n - 1) * stride;
}

// Always inlined: its weights then stay in registers for the contraction.
[[gnu::always_inline]] inline TricubicStencil Stencil(const GridSpec& spec,
                                                      const Eigen::Vector3d& u) {
  const int nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  double tx, ty, tz;
  const int ix = LocateAxis(u.x(), nx, &tx), iy = LocateAxis(u.y(), ny, &ty),
            iz = LocateAxis(u.z(), nz, &tz);
  TricubicStencil k;
  k.wx = CatmullRom(tx);
  k.wy = CatmullRom(ty);
  k.wz = CatmullRom(tz);
  AxisOffsets(ix, nx, 1, k.ox);
  AxisOffsets(iy, ny, nx, k.oy);
  AxisOffsets(iz, nz, static_cast<int64_t>(nx) * ny, k.oz);
  return k;
}

// A sample's ten sums (value, gradient and Hessian, in voxel units: the
// tricubic contraction's, or the trilinear interpolant's); T as in
// CubicWeightsOf (one point per lane).
template <typename T>
struct FieldSumsOf {
  T v{}, gx{}, gy{}, gz{}, hxx{}, hyy{}, hzz{}, hxy{}, hxz{}, hyz{};
};
using FieldSums = FieldSumsOf<double>;

// The sums over x and y of one layer, b[x order][y order]; V is a vector of
// doubles, one lane per layer (Contract) or per point (ContractPoints).
template <typename V>
struct LayerSums {
  V b00{}, b01{}, b02{}, b10{}, b11{}, b20{};
  LayerSums<double> Lane(int l) const { return {b00[l], b01[l], b02[l], b10[l], b11[l], b20[l]}; }
};

// Adds row b of a layer, its samples s[a] at x offsets a, to the layer's
// sums: the x sums from the lowest offset, then each y sum. W is double
// (every lane's weights the same) or V.
template <bool kDerivatives, typename W, typename V>
[[gnu::always_inline]] inline void AddRow(const CubicWeightsOf<W>& wx, const CubicWeightsOf<W>& wy,
                                          int b, const V s[4], LayerSums<V>* y) {
  const V a0 = wx.w[0] * s[0] + wx.w[1] * s[1] + wx.w[2] * s[2] + wx.w[3] * s[3];
  y->b00 += wy.w[b] * a0;
  if constexpr (kDerivatives) {
    const V a1 = wx.dw[0] * s[0] + wx.dw[1] * s[1] + wx.dw[2] * s[2] + wx.dw[3] * s[3];
    const V a2 = wx.ddw[0] * s[0] + wx.ddw[1] * s[1] + wx.ddw[2] * s[2] + wx.ddw[3] * s[3];
    y->b01 += wy.dw[b] * a0;
    y->b02 += wy.ddw[b] * a0;
    y->b10 += wy.w[b] * a1;
    y->b11 += wy.dw[b] * a1;
    y->b20 += wy.w[b] * a2;
  }
}

// Adds layer c's sums to the ten sums (T double, or one lane per point).
template <bool kDerivatives, typename T>
[[gnu::always_inline]] inline void AddLayer(const CubicWeightsOf<T>& wz, int c,
                                            const LayerSums<T>& y, FieldSumsOf<T>* sums) {
  sums->v += wz.w[c] * y.b00;
  if constexpr (kDerivatives) {
    sums->gx += wz.w[c] * y.b10;
    sums->gy += wz.w[c] * y.b01;
    sums->gz += wz.dw[c] * y.b00;
    sums->hxx += wz.w[c] * y.b20;
    sums->hyy += wz.w[c] * y.b02;
    sums->hzz += wz.ddw[c] * y.b00;
    sums->hxy += wz.w[c] * y.b11;
    sums->hxz += wz.dw[c] * y.b10;
    sums->hyz += wz.dw[c] * y.b01;
  }
}

// Four rows of four consecutive floats, rows[l][0..3], transposed into four
// vectors of doubles: s[a][l] = rows[l][a]. Four loads and eight shuffles
// instead of sixteen loads into lanes; the values are the same.
template <typename Vector>
[[gnu::always_inline]] inline void TransposeRows(const float* const rows[4], Vector s[4]) {
  using Floats = float __attribute__((vector_size(16)));
  Floats r[4];
  for (int l = 0; l < 4; ++l) std::memcpy(&r[l], rows[l], sizeof(Floats));
  const Floats t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 1, 5);
  const Floats t1 = __builtin_shufflevector(r[0], r[1], 2, 6, 3, 7);
  const Floats t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 1, 5);
  const Floats t3 = __builtin_shufflevector(r[2], r[3], 2, 6, 3, 7);
  s[0] = __builtin_convertvector(__builtin_shufflevector(t0, t2, 0, 1, 4, 5), Vector);
  s[1] = __builtin_convertvector(__builtin_shufflevector(t0, t2, 2, 3, 6, 7), Vector);
  s[2] = __builtin_convertvector(__builtin_shufflevector(t1, t3, 0, 1, 4, 5), Vector);
  s[3] = __builtin_convertvector(__builtin_shufflevector(t1, t3, 2, 3, 6, 7), Vector);
}

// The contraction over x, then y, then z, with the stencil's four z layers
// kLanes at a time side by side, one lane each (GCC's vector extension).
// Each lane runs the scalar contraction over x and y in its order, and each
// sum adds the layers' terms in order from the lowest, so the results are
// the scalar loops' to the bit at any kLanes. Only the value without
// kDerivatives (the derivative weights are then not read). kInteriorX: the
// four x samples are consecutive (none clamped at the border), so with four
// lanes each row of a layer is one load (TransposeRows).
template <int kLanes, bool kDerivatives, bool kInteriorX = false>
inline FieldSums Contract(const float* f, const TricubicStencil& k) {
  using Layers = Doubles<kLanes>;
  const CubicWeights &wx = k.wx, &wy = k.wy, &wz = k.wz;
  FieldSums sums;
  for (int first = 0; first < 4; first += kLanes) {
    LayerSums<Layers> y;
    for (int b = 0; b < 4; ++b) {
      Layers s[4];  // s[a]: the samples at x offset a of row b, per layer.
      if constexpr (kInteriorX && kLanes == 4) {
        const float* const rows[4] = {
            f + k.oz[0] + k.oy[b] + k.ox[0], f + k.oz[1] + k.oy[b] + k.ox[0],
            f + k.oz[2] + k.oy[b] + k.ox[0], f + k.oz[3] + k.oy[b] + k.ox[0]};
        TransposeRows(rows, s);
      } else {
        for (int a = 0; a < 4; ++a) {
          for (int l = 0; l < kLanes; ++l) s[a][l] = f[k.oz[first + l] + k.oy[b] + k.ox[a]];
        }
      }
      AddRow<kDerivatives>(wx, wy, b, s, &y);
    }
    for (int l = 0; l < kLanes; ++l) AddLayer<kDerivatives>(wz, first + l, y.Lane(l), &sums);
  }
  return sums;
}

// All four layers in one AVX register where the AVX2 code runs; two at a
// time in SSE registers otherwise (four lanes there would spill registers:
// 1.75x slower than the scalar loops with the Hessian).
template <bool kDerivatives>
inline FieldSums ContractLayers(const float* f, const TricubicStencil& k) {
  if (EVA_AVX2_CLONES_ON && __builtin_cpu_supports("avx2")) {
    return k.ox[3] == k.ox[0] + 3 ? Contract<4, kDerivatives, true>(f, k)
                                  : Contract<4, kDerivatives>(f, k);
  }
  return Contract<2, kDerivatives>(f, k);
}

// kLanes points side by side, one lane each: their weights, and the offsets
// of their samples as in TricubicStencil.
template <int kLanes>
struct PointLanes {
  using Vector = Doubles<kLanes>;
  CubicWeightsOf<Vector> wx, wy, wz;
  int64_t ox[kLanes][4], oy[kLanes][4], oz[kLanes][4];
};

// FieldSums, one lane per point.
template <int kLanes>
using SumLanes = FieldSumsOf<Doubles<kLanes>>;

// Lane l of the sums.
template <typename V>
FieldSums LaneOf(const FieldSumsOf<V>& t, int l) {
  return {t.v[l],   t.gx[l],  t.gy[l],  t.gz[l],  t.hxx[l],
          t.hyy[l], t.hzz[l], t.hxy[l], t.hxz[l], t.hyz[l]};
}

// Contract's sums for kLanes points at once, each lane doing what Contract
// does for its point, operation for operation (the x sums in the same
// order, each y and z sum from zero and from the lowest row and layer up):
// so every lane's sums are Contract's to the bit. Here the weights are
// vectors too, and no sum is reduced across lanes. kInteriorX: every
// point's four x samples are consecutive (none clamped at the border), so
// they are read from the row without their offsets.
template <int kLanes, bool kDerivatives, bool kInteriorX>
[[gnu::always_inline]] inline SumLanes<kLanes> ContractPoints(const float* f,
                                                              const PointLanes<kLanes>& k) {
  using Vector = typename PointLanes<kLanes>::Vector;
  const auto &wx = k.wx, &wy = k.wy, &wz = k.wz;
  SumLanes<kLanes> sums;
  for (int c = 0; c < 4; ++c) {
    LayerSums<Vector> y;
    for (int b = 0; b < 4; ++b) {
      Vector s[4];  // s[a]: the samples at x offset a of row b of layer c, per point.
      if constexpr (kInteriorX && kLanes == 4) {
        // Each point's four samples in one load, transposed into the lanes.
        const float* const rows[4] = {
            f + k.oz[0][c] + k.oy[0][b] + k.ox[0][0], f + k.oz[1][c] + k.oy[1][b] + k.ox[1][0],
            f + k.oz[2][c] + k.oy[2][b] + k.ox[2][0], f + k.oz[3][c] + k.oy[3][b] + k.ox[3][0]};
        TransposeRows(rows, s);
      } else {
        for (int l = 0; l < kLanes; ++l) {
          const float* row = f + k.oz[l][c] + k.oy[l][b];
          if constexpr (kInteriorX) {
            for (int a = 0; a < 4; ++a) s[a][l] = row[k.ox[l][0] + a];
          } else {
            for (int a = 0; a < 4; ++a) s[a][l] = row[k.ox[l][a]];
          }
        }
      }
      AddRow<kDerivatives>(wx, wy, b, s, &y);
    }
    AddLayer<kDerivatives>(wz, c, y, &sums);
  }
  return sums;
}

template <int kLanes, bool kDerivatives>
[[gnu::always_inline]] inline SumLanes<kLanes> ContractPoints(const float* f,
                                                              const PointLanes<kLanes>& k,
                                                              bool interior_x) {
  return interior_x ? ContractPoints<kLanes, kDerivatives, true>(f, k)
                    : ContractPoints<kLanes, kDerivatives, false>(f, k);
}

}  // namespace

namespace {
constexpr EnumName<Interpolation> kInterpolationNames[] = {
    {Interpolation::kTricubic, "tricubic"},
    {Interpolation::kTrilinear, "trilinear"},
    {Interpolation::kTrilinearDiagonalHessian, "trilinear-fd"}};
}  // namespace

Interpolation ParseInterpolation(const std::string& name) {
  return ParseEnum(kInterpolationNames, name, "interpolation");
}

std::string InterpolationName(Interpolation interpolation) {
  return NameOf(kInterpolationNames, interpolation);
}

namespace {

// Coordinate x along axis a (metres in), in voxel-centre units, projected
// onto the grid's centres (a NaN goes to the first centre instead of
// propagating): a double, or a vector of points' coordinates, lane by lane
// by the same operations. Sets `projected` where x was projected, and
// clears `inside` where it lies outside the grid (bools for a double, masks
// for a vector).
template <typename T, typename Mask>
[[gnu::always_inline]] inline void OntoAxisCentres(const GridSpec& spec, int a, T* x,
                                                   Mask* projected, Mask* inside) {
  const T zero{};
  const T hi = zero + (spec.dims[a] - 1.0);
  T u = (*x - spec.origin_m[a]) / spec.resolution_m - 0.5;
  u = u == u ? u : zero;  // NaN to the first centre.
  *projected = !(u >= 0.0 && u <= hi);
  *inside = *inside && u >= -0.5 && u < hi + 0.5;
  *x = u < zero ? zero : (hi < u ? hi : u);  // std::clamp's comparisons.
}

// p_m in voxel-centre units, projected onto the box of the grid's centres;
// with kFlags, which axes were projected and whether p_m lies inside the
// grid.
template <bool kFlags>
[[gnu::always_inline]] inline Eigen::Vector3d OntoCentres(const GridSpec& spec,
                                                          const Eigen::Vector3d& p_m,
                                                          bool clamped[3], bool* in_bounds) {
  Eigen::Vector3d u;
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    double x = p_m[a];
    bool projected;
    OntoAxisCentres(spec, a, &x, &projected, &inside);
    u[a] = x;
    if constexpr (kFlags) clamped[a] = projected;
  }
  if constexpr (kFlags) *in_bounds = inside;
  return u;
}

// The sample from its sums (voxel units): the value,
// and the gradient and Hessian (in metres, `inverse_resolution` 1/m) only
// where the value is below the limit.
inline DistanceSample SampleOfSums(const FieldSums& t, double derivatives_below_m,
                                   double inverse_resolution) {
  DistanceSample s;
  s.distance_m = t.v;
  if (!(t.v < derivatives_below_m)) return s;
  // Each entry scaled as it is stored (scaling the stored matrix in place
  // would read back, as vectors, what was just written as scalars).
  const double inv = inverse_resolution, inv2 = inv * inv;
  s.gradient << t.gx * inv, t.gy * inv, t.gz * inv;
  const double hxy = t.hxy * inv2, hxz = t.hxz * inv2, hyz = t.hyz * inv2;
  s.hessian << t.hxx * inv2, hxy, hxz, hxy, t.hyy * inv2, hyz, hxz, hyz, t.hzz * inv2;
  return s;
}

// Whether the derivatives may be wanted at a point, from the sample at the
// first corner of its cell: a distance field changes by at most the
// distance, and the corner is within a voxel's diagonal. A wrong guess costs
// a pass, never the result (EvaluateTricubic).
inline bool PredictedNear(double corner_m, double resolution_m, double derivatives_below_m) {
  return corner_m - resolution_m < derivatives_below_m;
}

// The flags of OntoCentres into the sample: whether the point is in the
// grid, and zero gradient and Hessian along the projected axes (the extended
// field is constant along them).
inline void ApplyProjection(const bool clamped[3], bool in_bounds, DistanceSample* s) {
  s->in_bounds = in_bounds;
  for (int a = 0; a < 3; ++a) {
    if (!clamped[a]) continue;
    s->gradient[a] = 0.0;
    s->hessian.row(a).setZero();
    s->hessian.col(a).setZero();
  }
}

// Whether a value is below the limit: v's, or one of the first `valid`
// lanes'.
inline bool AnyBelow(double v, int, double limit) { return v < limit; }
template <typename V>
inline bool AnyBelow(const V& v, int valid, double limit) {
  for (int l = 0; l < valid; ++l) {
    if (v[l] < limit) return true;
  }
  return false;
}

// Up to kLanes points of a batch, projected onto the grid's centres and
// located in their cells, one lane each (the single query's
// OntoAxisCentres and LocateAxis, on vectors). A partial group (valid <
// kLanes) repeats its last point in the lanes left over.
template <int kLanes>
struct PointGroup {
  using Vector = Doubles<kLanes>;
  using Mask = decltype(Vector{} < Vector{});

  [[gnu::always_inline]] PointGroup(const GridSpec& spec, const Eigen::Vector3d* points_m,
                                    int valid_points)
      : valid(valid_points) {
    Mask inside = ~Mask{};
    for (int a = 0; a < 3; ++a) {
      Vector x;
      for (int l = 0; l < kLanes; ++l) x[l] = points_m[std::min(l, valid - 1)][a];
      Mask projected;
      OntoAxisCentres(spec, a, &x, &projected, &inside);
      for (int l = 0; l < kLanes; ++l) clamped[l][a] = projected[l] != 0;
      const auto index = LocateAxis(x, spec.dims[a], &t[a]);
      for (int l = 0; l < kLanes; ++l) cell[a][l] = index[l];
    }
    for (int l = 0; l < kLanes; ++l) in_bounds[l] = inside[l] != 0;
  }

  // The valid points' samples from their sums, as Evaluate makes them.
  [[gnu::always_inline]] void Store(const FieldSumsOf<Vector>& sums, double derivatives_below_m,
                                    double inverse_resolution, DistanceSample* samples) const {
    for (int l = 0; l < valid; ++l) {
      samples[l] = SampleOfSums(LaneOf(sums, l), derivatives_below_m, inverse_resolution);
      ApplyProjection(clamped[l], in_bounds[l], &samples[l]);
    }
  }

  int valid;
  Vector t[3];          // Per axis, the points' fractions in their cells.
  int cell[3][kLanes];  // Per axis, the points' cell indices.
  bool clamped[kLanes][3], in_bounds[kLanes];
};

// EvaluateMany's tricubic queries, kLanes points at a time (ContractPoints):
// the same samples as Evaluate's, to the bit. A group computes the
// derivatives for all its points when one of them needs them; the others'
// values are the same (both passes compute the value by the same sums) and
// SampleOfSums drops their derivatives.
template <int kLanes>
[[gnu::always_inline]] inline void EvaluateTricubicGroups(const Esdf& esdf,
                                                          const Eigen::Vector3d* points_m,
                                                          int count, double derivatives_below_m,
                                                          DistanceSample* samples) {
  const GridSpec& spec = esdf.spec();
  const float* f = esdf.values().data();
  const int nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  const int64_t nxy = static_cast<int64_t>(nx) * ny;
  const double inverse_resolution = 1.0 / spec.resolution_m;
  for (int first = 0; first < count; first += kLanes) {
    const PointGroup<kLanes> g(spec, points_m + first, std::min(kLanes, count - first));
    PointLanes<kLanes> k;
    bool full = false, interior_x = true;
    for (int l = 0; l < kLanes; ++l) {
      AxisOffsets(g.cell[0][l], nx, 1, k.ox[l]);
      interior_x = interior_x && g.cell[0][l] >= 1 && g.cell[0][l] + 2 < nx;
      AxisOffsets(g.cell[1][l], ny, nx, k.oy[l]);
      AxisOffsets(g.cell[2][l], nz, nxy, k.oz[l]);
      full = full || PredictedNear(f[k.oz[l][1] + k.oy[l][1] + k.ox[l][1]], spec.resolution_m,
                                   derivatives_below_m);
    }
    k.wx = CatmullRom(g.t[0]);
    k.wy = CatmullRom(g.t[1]);
    k.wz = CatmullRom(g.t[2]);
    SumLanes<kLanes> sums;
    if (!full) {
      sums = ContractPoints<kLanes, false>(f, k, interior_x);
      full = AnyBelow(sums.v, g.valid, derivatives_below_m);
    }
    if (full) {
      AddDerivatives(&k.wx);
      AddDerivatives(&k.wy);
      AddDerivatives(&k.wz);
      sums = ContractPoints<kLanes, true>(f, k, interior_x);
    }
    g.Store(sums, derivatives_below_m, inverse_resolution, samples + first);
  }
}

// (The four-lane code is also compiled into the baseline x86-64 clone of
// EvaluateMany, unused there, and GCC notes that AVX vectors passed by
// value change the ABI: these helpers are always inlined, no ABI is
// concerned. GCC places the note at the end of the file.)
#pragma GCC diagnostic ignored "-Wpsabi"

// The trilinear interpolants (kTrilinear, kTrilinearDiagonalHessian) of
// one point (T double) or of a vector of points, one per lane: the cell's
// corners c[i][j][k] at corner (i, j, k), and for the diagonal Hessian the
// samples beyond its + corners, far[axis][a][b] at index + 2 along `axis`
// and corner (a, b) of the other two axes (in x, y, z order).
template <typename T>
struct TrilinearCell {
  T c[2][2][2];
  T far[3][2][2];
};

// Always inlined: as out-of-line functions the vector widths' bodies are
// the same instructions, which GCC folds into one, and -Warray-bounds then
// measures a two-lane cell with the four-lane type.
[[gnu::always_inline]] inline void SetLane(double* v, int, double x) { *v = x; }
template <typename V>
[[gnu::always_inline]] inline void SetLane(V* v, int l, double x) {
  (*v)[l] = x;
}

// o[axis][i]: the offset into the values of the sample at index[axis] + i
// along the axis, clamped to the grid (the index itself is on it), for i <
// kSamples: 2 for the cell's corners, 3 with the samples beyond its +
// corners.
template <int kSamples>
[[gnu::always_inline]] inline void CellOffsets(const GridSpec& spec, const int index[3],
                                               int64_t o[3][3]) {
  const int64_t stride[3] = {1, spec.dims.x(), static_cast<int64_t>(spec.dims.x()) * spec.dims.y()};
  for (int a = 0; a < 3; ++a) {
    o[a][0] = index[a] * stride[a];
    for (int i = 1; i < kSamples; ++i)
      o[a][i] = std::min(index[a] + i, spec.dims[a] - 1) * stride[a];
  }
}

template <typename T>
[[gnu::always_inline]] inline T Lerp(T a, T b, T t) {
  return a + (b - a) * t;
}

// The trilinear sums at fractions t of the lanes' cells (sample offsets
// o[lane], CellOffsets'). The corners' values, the edges along x, the faces
// and the value come first; the derivatives, by the product rule, only
// where a value (of the first `valid` lanes) is below the limit. In the
// diagonal-Hessian form the off-diagonal terms are zero, and the second
// differences reuse the corners already read: each axis adds the four
// samples at index + 2.
template <bool kDiagonalHessian, typename T>
[[gnu::always_inline]] inline FieldSumsOf<T> TrilinearSums(const float* f, const int64_t o[][3][3],
                                                           const T t[3], int valid,
                                                           double derivatives_below_m) {
  TrilinearCell<T> k;
  for (int l = 0; l < kLanesOf<T>; ++l) {  // Lane by lane: its offsets once.
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int m = 0; m < 2; ++m)
          SetLane(&k.c[i][j][m], l, f[o[l][2][m] + o[l][1][j] + o[l][0][i]]);
  }
  const T tx = t[0], ty = t[1], tz = t[2];
  T ex[2][2];
  for (int j = 0; j < 2; ++j)
    for (int m = 0; m < 2; ++m) ex[j][m] = Lerp(k.c[0][j][m], k.c[1][j][m], tx);
  const T fz0 = Lerp(ex[0][0], ex[1][0], ty), fz1 = Lerp(ex[0][1], ex[1][1], ty);
  FieldSumsOf<T> s;
  s.v = Lerp(fz0, fz1, tz);
  if (!AnyBelow(s.v, valid, derivatives_below_m)) return s;
  T dex[2][2];
  for (int j = 0; j < 2; ++j)
    for (int m = 0; m < 2; ++m) dex[j][m] = k.c[1][j][m] - k.c[0][j][m];
  const T dx_z0 = Lerp(dex[0][0], dex[1][0], ty), dx_z1 = Lerp(dex[0][1], dex[1][1], ty);
  const T dy_z0 = ex[1][0] - ex[0][0], dy_z1 = ex[1][1] - ex[0][1];
  s.gx = Lerp(dx_z0, dx_z1, tz);
  s.gy = Lerp(dy_z0, dy_z1, tz);
  s.gz = fz1 - fz0;
  if constexpr (kDiagonalHessian) {
    // Second differences at the cell's + corners along each axis (indices
    // i, i + 1, i + 2), bilinear across the other two.
    for (int l = 0; l < kLanesOf<T>; ++l) {
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          SetLane(&k.far[0][a][b], l, f[o[l][2][b] + o[l][1][a] + o[l][0][2]]);
          SetLane(&k.far[1][a][b], l, f[o[l][2][b] + o[l][1][2] + o[l][0][a]]);
          SetLane(&k.far[2][a][b], l, f[o[l][2][2] + o[l][1][b] + o[l][0][a]]);
        }
      }
    }
    T dd[3][2][2];  // As far, the second differences f(i + 2) - 2 f(i + 1) + f(i).
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        dd[0][a][b] = k.far[0][a][b] - 2.0 * k.c[1][a][b] + k.c[0][a][b];
        dd[1][a][b] = k.far[1][a][b] - 2.0 * k.c[a][1][b] + k.c[a][0][b];
        dd[2][a][b] = k.far[2][a][b] - 2.0 * k.c[a][b][1] + k.c[a][b][0];
      }
    }
    T h[3];  // Axis a's, bilinear in the other two axes' fractions.
    for (int a = 0; a < 3; ++a) {
      const T t0 = a == 0 ? ty : tx, t1 = a == 2 ? ty : tz;
      h[a] = Lerp(Lerp(dd[a][0][0], dd[a][1][0], t0), Lerp(dd[a][0][1], dd[a][1][1], t0), t1);
    }
    s.hxx = h[0];
    s.hyy = h[1];
    s.hzz = h[2];
  } else {
    s.hxy = Lerp(dex[1][0] - dex[0][0], dex[1][1] - dex[0][1], tz);
    s.hxz = dx_z1 - dx_z0;
    s.hyz = dy_z1 - dy_z0;
  }
  return s;
}

// EvaluateMany's trilinear queries, kLanes points at a time: TrilinearSums'
// operations lane by lane, so the same samples as Evaluate's, to the bit.
template <int kLanes, bool kDiagonalHessian>
[[gnu::always_inline]] inline void EvaluateTrilinearGroups(const Esdf& esdf,
                                                           const Eigen::Vector3d* points_m,
                                                           int count, double derivatives_below_m,
                                                           DistanceSample* samples) {
  const GridSpec& spec = esdf.spec();
  const double inverse_resolution = 1.0 / spec.resolution_m;
  for (int first = 0; first < count; first += kLanes) {
    const PointGroup<kLanes> g(spec, points_m + first, std::min(kLanes, count - first));
    int64_t o[kLanes][3][3];
    for (int l = 0; l < kLanes; ++l) {
      const int index[3] = {g.cell[0][l], g.cell[1][l], g.cell[2][l]};
      CellOffsets<kDiagonalHessian ? 3 : 2>(spec, index, o[l]);
    }
    const auto sums =
        TrilinearSums<kDiagonalHessian>(esdf.values().data(), o, g.t, g.valid, derivatives_below_m);
    g.Store(sums, derivatives_below_m, inverse_resolution, samples + first);
  }
}

// EvaluateMany's queries, kLanes points at a time.
template <int kLanes>
[[gnu::always_inline]] inline void EvaluateGroups(const Esdf& esdf, Interpolation interpolation,
                                                  const Eigen::Vector3d* points_m, int count,
                                                  double derivatives_below_m,
                                                  DistanceSample* samples) {
  switch (interpolation) {
    case Interpolation::kTricubic:
      return EvaluateTricubicGroups<kLanes>(esdf, points_m, count, derivatives_below_m, samples);
    case Interpolation::kTrilinear:
      return EvaluateTrilinearGroups<kLanes, false>(esdf, points_m, count, derivatives_below_m,
                                                    samples);
    case Interpolation::kTrilinearDiagonalHessian:
      return EvaluateTrilinearGroups<kLanes, true>(esdf, points_m, count, derivatives_below_m,
                                                   samples);
  }
}

}  // namespace

EVA_ALSO_FOR_AVX2 double EsdfInterpolator::Distance(const Eigen::Vector3d& p_m) const {
  if (interpolation_ != Interpolation::kTricubic) return Evaluate(p_m, -HUGE_VAL).distance_m;
  // The value alone needs no flags: no derivative is zeroed.
  const GridSpec& spec = esdf_->spec();
  const Eigen::Vector3d u = OntoCentres<false>(spec, p_m, nullptr, nullptr);
  return ContractLayers<false>(esdf_->values().data(), Stencil(spec, u)).v;
}

DistanceSample EsdfInterpolator::Evaluate(const Eigen::Vector3d& p_m) const {
  return Evaluate(p_m, HUGE_VAL);
}

DistanceSample EsdfInterpolator::Evaluate(const Eigen::Vector3d& p_m,
                                          double derivatives_below_m) const {
  bool clamped[3];
  bool in_bounds = true;
  const Eigen::Vector3d u = OntoCentres<true>(esdf_->spec(), p_m, clamped, &in_bounds);
  DistanceSample s = interpolation_ == Interpolation::kTricubic
                         ? EvaluateTricubic(u, derivatives_below_m)
                         : EvaluateTrilinear(u, derivatives_below_m);
  ApplyProjection(clamped, in_bounds, &s);
  return s;
}

// Also compiled for AVX2, where four points fill one register.
EVA_ALSO_FOR_AVX2 void EsdfInterpolator::EvaluateMany(const Eigen::Vector3d* points_m, int count,
                                                      double derivatives_below_m,
                                                      DistanceSample* samples) const {
  if (EVA_AVX2_CLONES_ON && __builtin_cpu_supports("avx2")) {
    EvaluateGroups<4>(*esdf_, interpolation_, points_m, count, derivatives_below_m, samples);
  } else {
    EvaluateGroups<2>(*esdf_, interpolation_, points_m, count, derivatives_below_m, samples);
  }
}

// This and Distance are also compiled for AVX2, where the four layers fill
// one register; without -ffast-math the compiler reorders no sum, so the
// values are the same either way.
EVA_ALSO_FOR_AVX2 DistanceSample
EsdfInterpolator::EvaluateTricubic(const Eigen::Vector3d& u, double derivatives_below_m) const {
  const float* f = esdf_->values().data();
  TricubicStencil k = Stencil(esdf_->spec(), u);
  // Contract x, then y, then z. The derivatives are wanted only below the
  // limit, which the value decides; when PredictedNear says "near", one pass
  // computes everything, otherwise a pass computes the value alone and the
  // full pass follows only if the value turned out below the limit. A wrong
  // guess costs a pass, never the result: both passes compute the value by
  // the same sums.
  const double resolution_m = esdf_->spec().resolution_m;
  if (!PredictedNear(f[k.oz[1] + k.oy[1] + k.ox[1]], resolution_m, derivatives_below_m)) {
    DistanceSample s;
    s.distance_m = ContractLayers<false>(f, k).v;
    if (!(s.distance_m < derivatives_below_m)) return s;
  }
  AddDerivatives(&k.wx);
  AddDerivatives(&k.wy);
  AddDerivatives(&k.wz);
  return SampleOfSums(ContractLayers<true>(f, k), derivatives_below_m, 1.0 / resolution_m);
}

DistanceSample EsdfInterpolator::EvaluateTrilinear(const Eigen::Vector3d& u,
                                                   double derivatives_below_m) const {
  const GridSpec& spec = esdf_->spec();
  int index[3];
  double t[3];
  for (int a = 0; a < 3; ++a) index[a] = LocateAxis(u[a], spec.dims[a], &t[a]);
  const float* f = esdf_->values().data();
  int64_t o[1][3][3];
  FieldSums sums;
  if (interpolation_ == Interpolation::kTrilinearDiagonalHessian) {
    CellOffsets<3>(spec, index, o[0]);
    sums = TrilinearSums<true>(f, o, t, 1, derivatives_below_m);
  } else {
    CellOffsets<2>(spec, index, o[0]);
    sums = TrilinearSums<false>(f, o, t, 1, derivatives_below_m);
  }
  return SampleOfSums(sums, derivatives_below_m, 1.0 / spec.resolution_m);
}

}  // namespace eva
