// A reference solver of the High-level MPCC in the paper's own formulation,
// for tests and benchmarks (not part of the library): the decision variables
// are the jerk inputs U, the states follow from the dense condensed matrices
// of eq. (A) and (B) (S = A U + B s_0), the objective is the same sum of the
// same terms (evaluated at each knot's state by eva's residual classes), its
// gradient is A^T times the gradient with respect to the states, and the
// minimizer is NLopt's LD_LBFGS, as the authors used it (vector storage 16).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eva/map/esdf_interpolator.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_trajectory.h"

namespace eva::test {

class CondensedMpccReference {
 public:
  CondensedMpccReference(const EsdfInterpolator& field, const ReferenceTrajectory& reference,
                         const HighLevelMpccOptions& options);
  ~CondensedMpccReference();

  struct Result {
    double initial_cost = 0.0, final_cost = 0.0;  // Paper units (sum of weighted squares).
    int evaluations = 0;
    double solve_ms = 0.0;
  };
  // Solves from `initial`; `jerks` (N x 4: x, y, z, theta) is the initial
  // guess on input and the solution on output.
  Result Solve(const MpccState& initial, std::vector<Eigen::Vector4d>* jerks);
  // The objective and its gradient with respect to the jerks.
  double Cost(const MpccState& initial, const std::vector<Eigen::Vector4d>& jerks,
              std::vector<Eigen::Vector4d>* gradient) const;

 private:
  struct Terms;
  Terms* terms_;
  HighLevelMpccOptions options_;
  Eigen::MatrixXd a_p_, a_v_, a_a_;  // d(p_i, v_i, a_i) / d u_j, knots 1..N x inputs 0..N-1.
};

}  // namespace eva::test
