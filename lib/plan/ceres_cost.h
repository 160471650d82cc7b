// CeresCost<Term>: a residual term with analytic derivatives as a Ceres cost
// function, internal to the planning layer, so that Ceres and eva's own
// solvers evaluate one definition of the term.
//
// A Term is a copyable value type with
//   using Sizes = ceres::SizedCostFunction<kResiduals, kBlockSizes...>;
//   bool Evaluate(double const* const* parameters, double* residuals,
//                 double** jacobians) const;
// whose Evaluate follows ceres::CostFunction::Evaluate's contract (row-major
// Jacobians; a null `jacobians`, or a null entry, asks for none).
#pragma once

#include <ceres/sized_cost_function.h>

namespace eva::internal {

// The number of residuals and of parameter blocks of a Term.
template <typename Sizes>
struct SizesOf;
template <int kNumResiduals, int... kBlockSizes>
struct SizesOf<ceres::SizedCostFunction<kNumResiduals, kBlockSizes...>> {
  static constexpr int kResiduals = kNumResiduals;
  static constexpr int kBlocks = sizeof...(kBlockSizes);
};
template <typename Term>
constexpr int kResidualsOf = SizesOf<typename Term::Sizes>::kResiduals;
template <typename Term>
constexpr int kBlocksOf = SizesOf<typename Term::Sizes>::kBlocks;

template <typename Term>
class CeresCost final : public Term::Sizes {
 public:
  explicit CeresCost(const Term& term) : term_(term) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return term_.Evaluate(parameters, residuals, jacobians);
  }

 private:
  Term term_;
};

}  // namespace eva::internal
