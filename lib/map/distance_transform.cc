#include "distance_transform.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "eva/common/avx2_clone.h"

namespace eva::internal {
namespace {

constexpr int kBlock = 16;  // Lines gathered together along y and z.

// Lines (or runs) with at most this many seeds are transformed by brute
// force (a minimum over the seeds for every sample, which vectorizes)
// instead of the envelope. Both give the same floats: the seeds' values and
// (q - p)^2 are integers held exactly, so each sum is rounded once, as the
// envelope's exact integer is when converted, and rounding keeps the order,
// so the minimum of the rounded sums is the rounded minimum. The brute
// force's cost grows with the square of the run, the envelope's with the
// run and its mispredicted branches: 64 on AVX2 (kr_forest_70's transform
// 1.3x faster than at 32), 32 with SSE2 only (at 64, 2.6x slower).
int BruteForceSeeds() { return EVA_AVX2_CLONES_ON && __builtin_cpu_supports("avx2") ? 64 : 32; }

// Buffers of the 1-D transforms, sized to the longest line.
struct LineWorkspace {
  std::vector<int32_t> vertex;     // Abscissae of the parabolas of the envelope.
  std::vector<int64_t> height;     // f(v) + v^2 of those parabolas.
  std::vector<float> lines;        // kBlock gathered lines of values.
  std::vector<uint8_t> occupied;   // And their occupancy.
  std::vector<float> seed_values;  // Values of the seeds at `vertex` (brute force).
  int brute_force_seeds = BruteForceSeeds();
  void Resize(int n) {
    vertex.resize(n + 2);
    seed_values.resize(n + 2);
    height.resize(n + 2);
    lines.resize(static_cast<size_t>(n) * kBlock);
    occupied.resize(static_cast<size_t>(n) * kBlock);
  }
};

// The lower envelope of the parabolas y = F_p - 2 p x + x^2 (F_p = f[p] + p^2)
// over one run of a line, built left to right and read at integer x.
//
// Parabolas r < p intersect at s(r, p) = (F_p - F_r) / (2 (p - r)). Adding q
// pops p (whose left boundary is s(r, p)) when s(p, q) <= s(r, p), i.e. when
// (F_q - F_p)(p - r) <= (F_p - F_r)(q - p); reading, the envelope moves past
// p to its successor t when s(p, t) < x, i.e. F_t - F_p < 2 x (t - p).
class Envelope {
 public:
  Envelope(int32_t* vertex, int64_t* height) : v_(vertex), h_(height) {}
  void Add(int32_t q, int64_t fq_plus_q2) {
    while (k_ >= 1) {
      const int64_t p = v_[k_], r = v_[k_ - 1];
      if ((fq_plus_q2 - h_[k_]) * (p - r) > (h_[k_] - h_[k_ - 1]) * (q - p)) break;
      --k_;
    }
    ++k_;
    v_[k_] = q;
    h_[k_] = fq_plus_q2;
  }
  bool Empty() const { return k_ < 0; }
  // Squared distance at x; calls must come with increasing x.
  int64_t At(int64_t x) {
    while (read_ < k_ && h_[read_ + 1] - h_[read_] < 2 * x * (v_[read_ + 1] - v_[read_])) ++read_;
    const int64_t d = x - v_[read_];
    return d * d + h_[read_] - static_cast<int64_t>(v_[read_]) * v_[read_];
  }

 private:
  int32_t* v_;
  int64_t* h_;
  int k_ = -1;
  int read_ = 0;
};

// GCC's vector extension: one AVX register, or two SSE ones.
using Lanes = float __attribute__((vector_size(32)));
constexpr int kLanes = sizeof(Lanes) / sizeof(float);

// BruteForceEnvelope's minima for kVectors vectors of kLanes samples from
// q (relative to q_from), stored up to n. The vectors' minima are
// independent chains through the seeds, so their latencies overlap; each
// lane takes the same minimum over the same seeds in the same order at any
// kVectors.
template <int kVectors>
[[gnu::always_inline]] inline void BruteForceVectors(const int32_t* at, const float* value,
                                                     int seeds, int q_from, int q, int n,
                                                     float* out) {
  const Lanes offsets = {0, 1, 2, 3, 4, 5, 6, 7};
  Lanes best[kVectors], qs[kVectors];
  for (int b = 0; b < kVectors; ++b) {
    // float{kNoSeed}, a copy: binding kNoSeed itself to the const reference
    // would take its address, which the Python module's PIC link rejects.
    best[b] = Lanes{} + float{kNoSeed};
    qs[b] = offsets + static_cast<float>(q + b * kLanes);
  }
  for (int s = 0; s < seeds; ++s) {
    const float p = static_cast<float>(at[s] - q_from);
    for (int b = 0; b < kVectors; ++b) {
      const Lanes d = qs[b] - p;
      const Lanes sum = d * d + value[s];
      best[b] = sum < best[b] ? sum : best[b];
    }
  }
  for (int b = 0; b < kVectors; ++b) {
    const int first = q + b * kLanes;
    if (first + kLanes <= n) {  // One vector store; lane by lane at the end of the range.
      std::memcpy(out + first, &best[b], sizeof(Lanes));
    } else {
      for (int l = 0; first + l < n; ++l) out[first + l] = best[b][l];
    }
  }
}

// BruteForceVectors<vectors> for a count known at run time, up to kMost.
template <int kMost>
[[gnu::always_inline]] inline void BruteForceLastVectors(int vectors, const int32_t* at,
                                                         const float* value, int seeds, int q_from,
                                                         int q, int n, float* out) {
  if (vectors == kMost) {
    BruteForceVectors<kMost>(at, value, seeds, q_from, q, n, out);
  } else if constexpr (kMost > 1) {
    BruteForceLastVectors<kMost - 1>(vectors, at, value, seeds, q_from, q, n, out);
  }
}

// out[q - q_from] = min over the seeds s of (q - at[s])^2 + value[s], for q
// in [q_from, q_to); kNoSeed without seeds. Vectorized over q: vectors of
// eight samples whose minima stay in registers across the seeds, four at a
// time; the same floats at any vector width. Always inlined into the two
// line transforms, which are also compiled for AVX2 (a call per line, not
// per run; a call would run the baseline SSE2 code, with which 64 seeds
// made the transform 2.6x slower than 32).
[[gnu::always_inline]] inline void BruteForceEnvelope(const int32_t* at, const float* value,
                                                      int seeds, int q_from, int q_to, float* out) {
  constexpr int kWide = 4;  // Vectors per pass (the minimum's latency over its throughput).
  const int n = q_to - q_from;
  int q = 0;
  for (; q + kWide * kLanes < n; q += kWide * kLanes) {
    BruteForceVectors<kWide>(at, value, seeds, q_from, q, n, out);
  }
  // The rest, 1 to kWide vectors, in one pass.
  BruteForceLastVectors<kWide>((n - q + kLanes - 1) / kLanes, at, value, seeds, q_from, q, n, out);
}

// One gathered line, in place: values (each voxel's own half, see the header)
// and occupancy. A maximal run [a, b] of voxels of one kind needs only its own
// values and the two voxels of the other kind that bound it (distance 0 there):
// every voxel of the other kind farther out, and every voxel of another run,
// is farther from all of the run than those two. So each run is transformed
// on its own, and each voxel is visited once.
EVA_ALSO_FOR_AVX2 void TransformLine(float* values, const uint8_t* occupied, int n,
                                     LineWorkspace* ws) {
  int a = 0;
  while (a < n) {
    const bool kind = occupied[a] != 0;
    int b = a;
    while (b + 1 < n && (occupied[b + 1] != 0) == kind) ++b;
    if (b - a + 3 <= ws->brute_force_seeds) {  // Short runs: the run's seeds and its two bounds.
      int32_t* at = ws->vertex.data();
      float* value = ws->seed_values.data();
      int seeds = 0;
      const auto add = [&](int p, float f) {
        at[seeds] = p;
        value[seeds++] = f;
      };
      if (a > 0) add(a - 1, 0.0f);
      for (int p = a; p <= b; ++p) {
        if (values[p] != kNoSeed) add(p, values[p]);
      }
      if (b + 1 < n) add(b + 1, 0.0f);
      if (seeds > 0) BruteForceEnvelope(at, value, seeds, a, b + 1, values + a);
      a = b + 1;
      continue;
    }
    Envelope env(ws->vertex.data(), ws->height.data());
    if (a > 0) env.Add(a - 1, static_cast<int64_t>(a - 1) * (a - 1));
    for (int p = a; p <= b; ++p) {
      if (values[p] != kNoSeed)
        env.Add(p, static_cast<int64_t>(values[p]) + static_cast<int64_t>(p) * p);
    }
    if (b + 1 < n) env.Add(b + 1, static_cast<int64_t>(b + 1) * (b + 1));
    if (!env.Empty()) {
      for (int q = a; q <= b; ++q) values[q] = static_cast<float>(env.At(q));
    }
    a = b + 1;
  }
}

// Whether each of the `width` lines starting at base (values) and occ_base
// (occupancy), n samples along strides `stride` and `occ_stride`, holds one
// value and one kind all along. The transform leaves such a line as it is:
// one run with no voxel of the other kind to bound it, whose parabolas all
// have the same height, so min_p (q - p)^2 + c = c at every q (and a line
// without seeds stays without). Forests of vertical obstacles make most
// lines along z so; comparing rows is a contiguous read, where transforming
// them gathers, transforms and scatters each line.
bool ConstantAlongAxis(const float* base, const uint8_t* occ_base, int64_t stride,
                       int64_t occ_stride, int n, int width) {
  for (int q = 1; q < n; ++q) {
    if (std::memcmp(base + q * stride, base, sizeof(float) * width) != 0 ||
        std::memcmp(occ_base + q * occ_stride, occ_base, width) != 0) {
      return false;
    }
  }
  return true;
}

// Transforms the lines of the box along axis 1 or 2 in place, those whose
// coordinate along the other of the two is in [o_begin, o_end).
void TransformAlongAxis(const GridSpec& spec, const uint8_t* occupancy, const Eigen::Vector3i& lo,
                        const Eigen::Vector3i& box, int axis, int o_begin, int o_end, float* data,
                        LineWorkspace* ws) {
  const int n = box[axis];
  const int other_axis = axis == 1 ? 2 : 1;
  const int64_t box_stride[3] = {1, box.x(), static_cast<int64_t>(box.x()) * box.y()};
  const int64_t grid_stride[3] = {1, spec.dims.x(),
                                  static_cast<int64_t>(spec.dims.x()) * spec.dims.y()};
  const uint8_t* grid_base = occupancy + spec.Index(lo);
  for (int o = o_begin; o < o_end; ++o) {
    for (int x0 = 0; x0 < box.x(); x0 += kBlock) {
      const int width = std::min(kBlock, box.x() - x0);
      float* base = data + o * box_stride[other_axis] + x0;
      const uint8_t* occ_base = grid_base + o * grid_stride[other_axis] + x0;
      if (ConstantAlongAxis(base, occ_base, box_stride[axis], grid_stride[axis], n, width)) {
        continue;
      }
      for (int q = 0; q < n; ++q) {
        const float* row = base + q * box_stride[axis];
        const uint8_t* occ_row = occ_base + q * grid_stride[axis];
        for (int b = 0; b < width; ++b) {
          ws->lines[static_cast<size_t>(b) * n + q] = row[b];
          ws->occupied[static_cast<size_t>(b) * n + q] = occ_row[b];
        }
      }
      for (int b = 0; b < width; ++b) {
        TransformLine(ws->lines.data() + static_cast<size_t>(b) * n,
                      ws->occupied.data() + static_cast<size_t>(b) * n, n, ws);
      }
      for (int q = 0; q < n; ++q) {
        float* row = base + q * box_stride[axis];
        for (int b = 0; b < width; ++b) row[b] = ws->lines[static_cast<size_t>(b) * n + q];
      }
    }
  }
}

// Along x, in slice k of the box: for each voxel, the squared distance to
// the nearest voxel of the other kind on the same line, by a forward and a
// backward scan.
void TransformAlongX(const GridSpec& spec, const uint8_t* occupancy, const Eigen::Vector3i& lo,
                     const Eigen::Vector3i& box, int k, float* out) {
  for (int j = 0; j < box.y(); ++j) {
    const uint8_t* occ = occupancy + spec.Index(lo.x(), lo.y() + j, lo.z() + k);
    float* line = out + box.x() * (j + static_cast<int64_t>(box.y()) * k);
    int last[2] = {-1, -1};  // Last free, last occupied voxel seen.
    for (int i = 0; i < box.x(); ++i) {
      const int kind = occ[i] != 0;
      last[kind] = i;
      const int other = last[1 - kind];
      const float d = static_cast<float>(i - other);
      line[i] = other >= 0 ? d * d : kNoSeed;
    }
    last[0] = last[1] = -1;
    for (int i = box.x() - 1; i >= 0; --i) {
      const int kind = occ[i] != 0;
      last[kind] = i;
      const int other = last[1 - kind];
      if (other >= 0) {
        const float d = static_cast<float>(other - i);
        line[i] = std::min(line[i], d * d);
      }
    }
  }
}

// Whether slice k of the box [lo, lo + box) holds the same occupancy as
// slice k - 1.
bool SameSliceOccupancy(const GridSpec& spec, const uint8_t* occupancy, const Eigen::Vector3i& lo,
                        const Eigen::Vector3i& box, int k) {
  for (int j = 0; j < box.y(); ++j) {
    const uint8_t* row = occupancy + spec.Index(lo.x(), lo.y() + j, lo.z() + k);
    const uint8_t* below = occupancy + spec.Index(lo.x(), lo.y() + j, lo.z() + k - 1);
    if (std::memcmp(row, below, static_cast<size_t>(box.x())) != 0) return false;
  }
  return true;
}

// The 1-D transform of a line of squared distances in place, every `stride`
// floats: value[q] = min over p of (q - p)^2 + value[p], over the samples that
// are not kNoSeed, all of which lie in [seed_from, seed_to) (a line without
// any is left as it is).
EVA_ALSO_FOR_AVX2 void TransformSeededLine(float* line, int64_t stride, int n, int seed_from,
                                           int seed_to, LineWorkspace* ws) {
  if (seed_to - seed_from <= ws->brute_force_seeds) {
    int32_t* at = ws->vertex.data();
    float* value = ws->seed_values.data();
    int seeds = 0;
    for (int p = seed_from; p < seed_to; ++p) {
      if (line[p * stride] == kNoSeed) continue;
      at[seeds] = p;
      value[seeds++] = line[p * stride];
    }
    if (seeds == 0) return;
    float* out = stride == 1 ? line : ws->lines.data();
    BruteForceEnvelope(at, value, seeds, 0, n, out);
    if (stride != 1) {
      for (int q = 0; q < n; ++q) line[q * stride] = out[q];
    }
    return;
  }
  Envelope env(ws->vertex.data(), ws->height.data());
  for (int p = seed_from; p < seed_to; ++p) {
    const float value = line[p * stride];
    if (value != kNoSeed) env.Add(p, static_cast<int64_t>(value) + int64_t{p} * p);
  }
  if (env.Empty()) return;
  for (int q = 0; q < n; ++q) line[q * stride] = static_cast<float>(env.At(q));
}

}  // namespace

void SquaredDistanceToOtherKind(const GridSpec& spec, const uint8_t* occupancy,
                                const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                std::vector<float>* squared) {
  const Eigen::Vector3i box = hi - lo;
  const int64_t count = static_cast<int64_t>(box.x()) * box.y() * box.z();
  squared->resize(std::max<int64_t>(count, 0));
  if (count <= 0) return;
  LineWorkspace ws;
  ws.Resize(std::max(box.y(), box.z()));
  // Slice by slice along z, the passes along x and y; a slice whose
  // occupancy in the box is its predecessor's has its values too, copied
  // (maps extruded along z, as forests of vertical obstacles, compute one).
  const int64_t slice = static_cast<int64_t>(box.x()) * box.y();
  float* data = squared->data();
  for (int k = 0; k < box.z(); ++k) {
    if (k > 0 && SameSliceOccupancy(spec, occupancy, lo, box, k)) {
      std::copy(data + (k - 1) * slice, data + k * slice, data + k * slice);
      continue;
    }
    TransformAlongX(spec, occupancy, lo, box, k, data);
    TransformAlongAxis(spec, occupancy, lo, box, 1, k, k + 1, data, &ws);
  }
  TransformAlongAxis(spec, occupancy, lo, box, 2, 0, box.y(), data, &ws);
}

void SquaredDistanceToOccupiedIn(const GridSpec& spec, const uint8_t* occupancy,
                                 const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                 const Eigen::Vector3i& seed_lo, const Eigen::Vector3i& seed_hi,
                                 std::vector<float>* squared) {
  const Eigen::Vector3i box = hi - lo;
  const int64_t count = static_cast<int64_t>(box.x()) * box.y() * box.z();
  squared->assign(std::max<int64_t>(count, 0), float{kNoSeed});  // A copy, as above.
  if (count <= 0) return;
  // The sub-box in box coordinates.
  const Eigen::Vector3i sl = seed_lo.cwiseMax(lo).cwiseMin(hi) - lo;
  const Eigen::Vector3i sh = (seed_hi.cwiseMin(hi) - lo).cwiseMax(sl);
  if (((sh - sl).array() <= 0).any()) return;
  // Passes along a1 (the lines through the sub-box), a2 (the slab through it
  // along a3) and a3 (every line): the order with the fewest voxels visited.
  const Eigen::Vector3i seeds = sh - sl;
  std::array<int, 3> axes = {0, 1, 2}, best = axes;
  int64_t best_cost = -1;
  do {
    const auto [a1, a2, a3] = axes;
    const int64_t cost =
        int64_t{box[a1]} * seeds[a2] * seeds[a3] + int64_t{box[a1]} * box[a2] * seeds[a3] + count;
    if (best_cost < 0 || cost < best_cost) best_cost = cost, best = axes;
  } while (std::next_permutation(axes.begin(), axes.end()));
  // Plain variables, not a structured binding: lambdas capture them (C++17,
  // and clang 14, the fuzz build's compiler, refuse to capture bindings).
  const int a1 = best[0], a2 = best[1], a3 = best[2];
  const int64_t stride[3] = {1, box.x(), static_cast<int64_t>(box.x()) * box.y()};
  const int64_t grid_stride[3] = {1, spec.dims.x(),
                                  static_cast<int64_t>(spec.dims.x()) * spec.dims.y()};
  float* data = squared->data();
  const uint8_t* grid_base = occupancy + spec.Index(lo);
  // Along a1: the distance to the nearest occupied voxel of the sub-box on
  // the same line, by a forward and a backward scan.
  for (int w = sl[a3]; w < sh[a3]; ++w) {
    for (int u = sl[a2]; u < sh[a2]; ++u) {
      float* line = data + u * stride[a2] + w * stride[a3];
      const uint8_t* occ = grid_base + u * grid_stride[a2] + w * grid_stride[a3];
      const auto seed = [&](int i) {
        return i >= sl[a1] && i < sh[a1] && occ[i * grid_stride[a1]] != 0;
      };
      for (int i = 0, last = -1; i < box[a1]; ++i) {
        if (seed(i)) last = i;
        if (last >= 0) line[i * stride[a1]] = static_cast<float>((i - last) * (i - last));
      }
      for (int i = box[a1] - 1, last = -1; i >= 0; --i) {
        if (seed(i)) last = i;
        float& value = line[i * stride[a1]];
        if (last >= 0) value = std::min(value, static_cast<float>((last - i) * (last - i)));
      }
    }
  }
  // Lines along a2 hold values only where pass 1 wrote (a2 in the sub-box),
  // lines along a3 only where pass 2 did (a3 in it).
  LineWorkspace ws;
  ws.Resize(box.maxCoeff());
  for (int w = sl[a3]; w < sh[a3]; ++w) {
    for (int t = 0; t < box[a1]; ++t) {
      TransformSeededLine(data + t * stride[a1] + w * stride[a3], stride[a2], box[a2], sl[a2],
                          sh[a2], &ws);
    }
  }
  for (int u = 0; u < box[a2]; ++u) {
    for (int t = 0; t < box[a1]; ++t) {
      TransformSeededLine(data + t * stride[a1] + u * stride[a2], stride[a3], box[a3], sl[a3],
                          sh[a3], &ws);
    }
  }
}

}  // namespace eva::internal
