#include "eva/log/trajectory_differentiator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "eva/common/error.h"

namespace eva {

bool DifferentiatorOptions::IsValid(std::string* error) const {
  std::string e;
  if (!std::isfinite(half_window_s) || half_window_s < 0.0) {
    e = "differentiator: half_window_s must be zero or positive";
  } else if (min_samples < 3) {
    e = "differentiator: min_samples must be at least 3";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

namespace {

// Per sample, the piece [begin, end) of samples it may be fitted on: the
// samples between two breaks, or all of them where that piece has fewer
// than 3.
struct Piece {
  int begin, end;
};
std::vector<Piece> PiecesBetween(const std::vector<TrajectorySample>& s,
                                 std::vector<double> breaks_s) {
  const int n = static_cast<int>(s.size());
  std::sort(breaks_s.begin(), breaks_s.end());
  std::vector<Piece> pieces(n, Piece{0, n});
  int begin = 0;
  size_t next_break = 0;
  for (int i = 0; i <= n; ++i) {
    bool ends = i == n;
    while (i < n && next_break < breaks_s.size() && breaks_s[next_break] <= s[i].t_s) {
      ends = true;
      ++next_break;
    }
    if (!ends || i == begin) continue;
    if (i - begin >= 3) {
      for (int k = begin; k < i; ++k) pieces[k] = {begin, i};
    }
    begin = i;
  }
  return pieces;
}

}  // namespace

void DifferentiateTrajectory(Trajectory* trajectory, const DifferentiatorOptions& options,
                             const std::vector<double>& breaks_s) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  auto& s = trajectory->samples;
  const int n = static_cast<int>(s.size());
  if (n < options.min_samples) {
    throw Error("differentiator: " + std::to_string(n) + " samples, at least " +
                std::to_string(options.min_samples) + " are needed to derive velocities");
  }
  const bool need_v = !trajectory->has_velocity;
  const bool need_a = !trajectory->has_acceleration;
  if (!need_v && !need_a) return;
  const std::vector<Piece> pieces = PiecesBetween(s, breaks_s);
  int lo = 0, hi = 0;  // Window [lo, hi).
  for (int i = 0; i < n; ++i) {
    const double t = s[i].t_s;
    while (s[lo].t_s < t - options.half_window_s) ++lo;
    hi = std::max(hi, i + 1);
    while (hi < n && s[hi].t_s <= t + options.half_window_s) ++hi;
    const Piece piece = pieces[i];
    int a = std::max(lo, piece.begin), b = std::min(hi, piece.end);
    const int wanted = std::min(options.min_samples, piece.end - piece.begin);
    while (b - a < wanted) {  // Widen towards the nearer neighbour.
      const bool left_ok = a > piece.begin, right_ok = b < piece.end;
      if (left_ok && (!right_ok || t - s[a - 1].t_s <= s[b].t_s - t)) {
        --a;
      } else {
        ++b;
      }
    }
    // Normal equations of the quadratic fit, in time units scaled by the
    // window so that they stay well conditioned.
    const double scale = std::max(s[b - 1].t_s - t, t - s[a].t_s);
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d atp = Eigen::Matrix3d::Zero();  // Column per axis.
    for (int k = a; k < b; ++k) {
      const double tau = (s[k].t_s - t) / scale;
      const Eigen::Vector3d basis(1.0, tau, tau * tau);
      ata += basis * basis.transpose();
      atp += basis * s[k].position_m.transpose();
    }
    const Eigen::Matrix3d c = ata.ldlt().solve(atp);  // Row r: coefficient r per axis.
    if (need_v) s[i].velocity_mps = c.row(1).transpose() / scale;
    if (need_a) s[i].acceleration_mps2 = 2.0 * c.row(2).transpose() / (scale * scale);
  }
  if (need_v) {
    trajectory->has_velocity = true;
    trajectory->velocity_source = "derived";
  }
  if (need_a) {
    trajectory->has_acceleration = true;
    trajectory->acceleration_source = "derived";
  }
}

}  // namespace eva
