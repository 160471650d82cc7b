#include "map/distance_transform.h"

#include <algorithm>

namespace eva::internal {
namespace {

constexpr int kBlock = 16;  // Lines gathered together along y and z.

// Reusable buffers of the 1-D transform, sized to the longest line.
struct LineWorkspace {
  std::vector<int> parabola_vertex;
  std::vector<double> boundary;
  std::vector<float> input;
  std::vector<float> output;
  void Resize(int n) {
    parabola_vertex.resize(n);
    boundary.resize(n + 1);
    input.resize(static_cast<size_t>(n) * kBlock);
    output.resize(static_cast<size_t>(n) * kBlock);
  }
};

// out[q] = min_p (f[p] + (q - p)^2) over p with finite f[p]; kNoSeed if none.
void Transform1d(const float* f, int n, float* out, LineWorkspace* ws) {
  int* v = ws->parabola_vertex.data();
  double* z = ws->boundary.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNoSeed) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    double s;
    while (true) {
      const int p = v[k];
      s = (fq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] is -infinity, so k never drops below 0.
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(out, out + n, kNoSeed);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = static_cast<float>(q - v[k]);
    out[q] = dq * dq + f[v[k]];
  }
}

// Transforms the lines of `buf` (box layout, x fastest) along axis 1 or 2,
// in place, gathering kBlock neighbouring lines along x at a time.
void TransformAlongAxis(std::vector<float>* buf, const Eigen::Vector3i& box, int axis,
                        LineWorkspace* ws) {
  const int64_t stride = axis == 1 ? box.x() : static_cast<int64_t>(box.x()) * box.y();
  const int n = box[axis];
  const int other = axis == 1 ? box.z() : box.y();
  const int64_t other_stride = axis == 1 ? static_cast<int64_t>(box.x()) * box.y() : box.x();
  float* data = buf->data();
  for (int o = 0; o < other; ++o) {
    for (int x0 = 0; x0 < box.x(); x0 += kBlock) {
      const int width = std::min(kBlock, box.x() - x0);
      float* base = data + o * other_stride + x0;
      for (int q = 0; q < n; ++q) {
        const float* row = base + q * stride;
        for (int b = 0; b < width; ++b) ws->input[static_cast<size_t>(b) * n + q] = row[b];
      }
      for (int b = 0; b < width; ++b) {
        Transform1d(ws->input.data() + static_cast<size_t>(b) * n, n,
                    ws->output.data() + static_cast<size_t>(b) * n, ws);
      }
      for (int q = 0; q < n; ++q) {
        float* row = base + q * stride;
        for (int b = 0; b < width; ++b) row[b] = ws->output[static_cast<size_t>(b) * n + q];
      }
    }
  }
}

}  // namespace

void SquaredDistanceTransform(const GridSpec& spec, const uint8_t* occupancy, uint8_t seed_value,
                              const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                              std::vector<float>* squared_distance) {
  const Eigen::Vector3i box = hi - lo;
  const int64_t count = static_cast<int64_t>(box.x()) * box.y() * box.z();
  squared_distance->assign(count, kNoSeed);
  if (count <= 0) return;
  float* out = squared_distance->data();

  // Along x: distance to the nearest seed on the same line, by two scans.
  for (int k = 0; k < box.z(); ++k) {
    for (int j = 0; j < box.y(); ++j) {
      const uint8_t* occ = occupancy + spec.Index(lo.x(), lo.y() + j, lo.z() + k);
      float* line = out + box.x() * (j + static_cast<int64_t>(box.y()) * k);
      int last_seed = -1;
      for (int i = 0; i < box.x(); ++i) {
        if (occ[i] == seed_value) last_seed = i;
        if (last_seed >= 0) {
          const float d = static_cast<float>(i - last_seed);
          line[i] = d * d;
        }
      }
      last_seed = -1;
      for (int i = box.x() - 1; i >= 0; --i) {
        if (occ[i] == seed_value) last_seed = i;
        if (last_seed >= 0) {
          const float d = static_cast<float>(last_seed - i);
          line[i] = std::min(line[i], d * d);
        }
      }
    }
  }

  LineWorkspace ws;
  ws.Resize(std::max(box.y(), box.z()));
  TransformAlongAxis(squared_distance, box, 1, &ws);
  TransformAlongAxis(squared_distance, box, 2, &ws);
}

}  // namespace eva::internal
