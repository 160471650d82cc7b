#include "eva/eval/trajectory_association.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "eva/common/error.h"

namespace eva {

bool AssociationOptions::IsValid(std::string* error) const {
  std::string e;
  if (!std::isfinite(max_dt_s) || max_dt_s < 0.0)
    e = "--max-dt must be zero or positive";
  else if (!std::isfinite(max_gap_s) || max_gap_s <= 0.0)
    e = "--max-gap must be positive";
  else if (!std::isfinite(est_time_offset_s))
    e = "the time offset must be finite";
  if (e.empty()) return true;
  if (error != nullptr) *error = "association: " + e;
  return false;
}

std::string Association::Describe() const {
  char s[160];
  std::snprintf(s, sizeof(s), "matched %d of %d samples (%.1f %%), largest |dt| %.4f s", matched(),
                candidates, candidates > 0 ? 100.0 * matched() / candidates : 0.0, max_abs_dt_s);
  return s;
}

Association AssociateTrajectories(const Trajectory& ref, const Trajectory& est,
                                  const AssociationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  Association a;
  a.candidates = static_cast<int>(est.size());
  const auto& r = ref.samples;
  if (r.empty()) return a;
  const auto later = [](const TrajectorySample& s, double t) { return s.t_s < t; };
  for (size_t i = 0; i < est.size(); ++i) {
    const double t = est.samples[i].t_s + options.est_time_offset_s;
    const auto hi = std::lower_bound(r.begin(), r.end(), t, later);  // First >= t.
    if (options.interpolate) {
      if (hi == r.end() || (hi == r.begin() && hi->t_s > t)) continue;
      if (hi->t_s == t) {
        a.ref_position_m.push_back(hi->position_m);
        a.ref_velocity_mps.push_back(hi->velocity_mps);
      } else {
        const auto lo = hi - 1;
        if (hi->t_s - lo->t_s > options.max_gap_s) continue;
        const double f = (t - lo->t_s) / (hi->t_s - lo->t_s);
        a.ref_position_m.push_back((1 - f) * lo->position_m + f * hi->position_m);
        a.ref_velocity_mps.push_back((1 - f) * lo->velocity_mps + f * hi->velocity_mps);
      }
    } else {
      auto best = hi;
      if (best == r.end() || (best != r.begin() && t - (best - 1)->t_s < best->t_s - t)) --best;
      const double dt = std::abs(best->t_s - t);
      if (dt > options.max_dt_s) continue;
      a.max_abs_dt_s = std::max(a.max_abs_dt_s, dt);
      a.ref_position_m.push_back(best->position_m);
      a.ref_velocity_mps.push_back(best->velocity_mps);
    }
    a.t_s.push_back(t);
    a.est_index.push_back(static_cast<int>(i));
  }
  return a;
}

}  // namespace eva
