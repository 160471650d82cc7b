#include "map/distance_transform.h"

#include <algorithm>

namespace eva::internal {
namespace {

constexpr int kBlock = 16;              // Lines gathered together along y and z.
constexpr int64_t kNone = INT64_MAX;    // No seed, in the integer envelope.

// Buffers of the 1-D transforms, sized to the longest line.
struct LineWorkspace {
  std::vector<int32_t> vertex;  // Abscissae of the parabolas of the envelope.
  std::vector<int64_t> height;  // f(v) + v^2 of those parabolas.
  std::vector<int64_t> f;       // One channel of one line.
  std::vector<int64_t> out;
  std::vector<float> lines;     // kBlock gathered lines of values.
  std::vector<uint8_t> occupied;  // And their occupancy.
  void Resize(int n) {
    vertex.resize(n);
    height.resize(n);
    f.resize(n);
    out.resize(n);
    lines.resize(static_cast<size_t>(n) * kBlock);
    occupied.resize(static_cast<size_t>(n) * kBlock);
  }
};

// out[q] = min_p (f[p] + (q - p)^2) over p with f[p] != kNone; kNone if none.
//
// Parabola p is F_p + x^2 - 2 p x with F_p = f[p] + p^2. Parabolas r < p
// intersect at s(r, p) = (F_p - F_r) / (2 (p - r)). Adding q pops p (whose
// left boundary is s(r, p)) when s(p, q) <= s(r, p), i.e. when
// (F_q - F_p)(p - r) <= (F_p - F_r)(q - p); reading, the envelope moves past
// p to its successor t when s(p, t) < x, i.e. F_t - F_p < 2 x (t - p).
void Envelope1d(const int64_t* f, int n, int64_t* out, LineWorkspace* ws) {
  int32_t* v = ws->vertex.data();
  int64_t* h = ws->height.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNone) continue;
    const int64_t fq = f[q] + static_cast<int64_t>(q) * q;
    while (k >= 1) {
      const int64_t p = v[k], r = v[k - 1];
      if ((fq - h[k]) * (p - r) > (h[k] - h[k - 1]) * (q - p)) break;
      --k;
    }
    ++k;
    v[k] = q;
    h[k] = fq;
  }
  if (k < 0) {
    std::fill(out, out + n, kNone);
    return;
  }
  const int last = k;
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (k < last && h[k + 1] - h[k] < 2LL * q * (v[k + 1] - v[k])) ++k;
    const int64_t dq = q - v[k];
    out[q] = dq * dq + (h[k] - static_cast<int64_t>(v[k]) * v[k]);
  }
}

// One gathered line: values (each voxel's own half) and occupancy. Runs the
// envelope of each kind present on the line, in place.
void TransformLine(float* values, const uint8_t* occupied, int n, LineWorkspace* ws) {
  bool any_free = false, any_occupied = false;
  for (int q = 0; q < n; ++q) (occupied[q] ? any_occupied : any_free) = true;
  for (int kind = 0; kind < 2; ++kind) {
    // kind 0: distance to occupied, stored on free voxels (seeds: occupied, f = 0);
    // kind 1: distance to free, stored on occupied voxels.
    const bool stored_on_occupied = kind == 1;
    if (!(stored_on_occupied ? any_occupied : any_free)) continue;
    for (int q = 0; q < n; ++q) {
      const bool own = (occupied[q] != 0) == stored_on_occupied;
      ws->f[q] = !own ? 0 : values[q] == kNoSeed ? kNone : static_cast<int64_t>(values[q]);
    }
    Envelope1d(ws->f.data(), n, ws->out.data(), ws);
    for (int q = 0; q < n; ++q) {
      if ((occupied[q] != 0) != stored_on_occupied) continue;
      values[q] = ws->out[q] == kNone ? kNoSeed : static_cast<float>(ws->out[q]);
    }
  }
}

// Transforms the lines of the box along axis 1 or 2 in place.
void TransformAlongAxis(const GridSpec& spec, const uint8_t* occupancy, const Eigen::Vector3i& lo,
                        const Eigen::Vector3i& box, int axis, float* data, LineWorkspace* ws) {
  const int n = box[axis];
  const int other_axis = axis == 1 ? 2 : 1;
  const int64_t box_stride[3] = {1, box.x(), static_cast<int64_t>(box.x()) * box.y()};
  const int64_t grid_stride[3] = {1, spec.dims.x(), static_cast<int64_t>(spec.dims.x()) * spec.dims.y()};
  const uint8_t* grid_base = occupancy + spec.Index(lo);
  for (int o = 0; o < box[other_axis]; ++o) {
    for (int x0 = 0; x0 < box.x(); x0 += kBlock) {
      const int width = std::min(kBlock, box.x() - x0);
      float* base = data + o * box_stride[other_axis] + x0;
      const uint8_t* occ_base = grid_base + o * grid_stride[other_axis] + x0;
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

// Along x: for each voxel, the squared distance to the nearest voxel of the
// other kind on the same line, by a forward and a backward scan.
void TransformAlongX(const GridSpec& spec, const uint8_t* occupancy, const Eigen::Vector3i& lo,
                     const Eigen::Vector3i& box, float* out) {
  for (int k = 0; k < box.z(); ++k) {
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
  TransformAlongX(spec, occupancy, lo, box, squared->data());
  TransformAlongAxis(spec, occupancy, lo, box, 1, squared->data(), &ws);
  TransformAlongAxis(spec, occupancy, lo, box, 2, squared->data(), &ws);
}

}  // namespace eva::internal
