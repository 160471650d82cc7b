// The state-dependent directional metric of SDDM (Li, Arslan, Atanasov, ICRA
// 2020), in 3-D:
//   Q(v) = c2 I + (c1 - c2) v v^T / |v|^2,   Q = c1 I when |v| is tiny,
// eigenvalue c1 along v and c2 across it. With c1 < c2 (defaults 1 and 4) an
// obstacle straight ahead at distance r is at Q-distance sqrt(c1) r, a lateral
// one at sqrt(c2) r: lateral obstacles look farther away. For any x,
// sqrt(min(c1, c2)) |x| <= |x|_Q <= sqrt(max(c1, c2)) |x|.
#pragma once

#include <Eigen/Core>

namespace eva {

struct DirectionalMetric {
  double along = 1.0;   // c1: the eigenvalue along the direction.
  double across = 4.0;  // c2: the eigenvalue across it.
  // Below this length (m) the direction is undefined and Q = c1 I.
  double min_direction_norm = 1e-6;

  Eigen::Matrix3d Matrix(const Eigen::Vector3d& direction) const;
  double smallest_eigenvalue() const { return along < across ? along : across; }
  double largest_eigenvalue() const { return along < across ? across : along; }
  bool IsValid() const;  // Both eigenvalues positive and finite.
};

}  // namespace eva
