#include "eva/solve/sparse_levenberg_marquardt.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include "eva/common/error.h"
#include "eva/solve/simplicial_ldlt.h"

namespace eva::internal {
namespace {

// Ceres' defaults (Solver::Options) that the iteration depends on.
constexpr double kInitialRadius = 1e4, kMaxRadius = 1e16, kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kGradientTolerance = 1e-10, kParameterTolerance = 1e-8;
constexpr int kMaxConsecutiveInvalidSteps = 5;

// A residual block in the solver's layout. Its cells are its free
// parameter blocks, in the block's order; `sorted` lists them by column
// block, as Ceres' block-sparse Jacobian keeps them.
struct Block {
  int residuals = 0;
  int row = 0;  // Its first residual's row in J.
  int num_parameters = 0;
  std::array<int, 3> parameters{};  // The problem's parameter blocks.
  std::array<int, 3> cell_of{};     // Per parameter: its cell, or -1 if constant.
  int num_cells = 0;
  std::array<int, 3> cell_column{};  // Per cell: its column block.
  std::array<int, 3> cell_values{};  // Per cell: its Jacobian in jacobian_.
  std::array<int, 3> sorted{};       // The cells by column block.
  // Per cell: its Jacobian at x is 3 x 3 and diagonal (see Diagonal).
  std::array<bool, 3> diagonal{};
};

// Calls f with a block's residual count (1-3) as a compile-time constant,
// so that the kernels below are straight-line code.
template <typename F>
[[gnu::always_inline]] inline void WithRows(int rows, F&& f) {
  if (rows == 1) {
    f(std::integral_constant<int, 1>());
  } else if (rows == 2) {
    f(std::integral_constant<int, 2>());
  } else {
    f(std::integral_constant<int, 3>());
  }
}

// Ceres' small kernels (small_blas.h, the loops it runs for blocks of at
// most 3 rows and 3 columns): every entry summed from 0.0 over the rows in
// ascending order, then added (c += ...). A `diagonal` block (3 x 3, its
// off-diagonal entries exactly zero, as the similarity and smoothness
// terms' are) skips the products with those zeros: with finite factors they
// are zeros, which change no sum of Ceres' (the sums start at +0.0 and never
// become -0.0, so adding +0.0 or -0.0 to them leaves every bit).
inline bool Diagonal(const double* a) {
  return a[1] == 0.0 && a[2] == 0.0 && a[3] == 0.0 && a[5] == 0.0 && a[6] == 0.0 && a[7] == 0.0;
}
// c[0..2] += A^T b, A kRows x 3.
template <int kRows>
[[gnu::always_inline]] inline void AddTransposeTimes(const double* a, bool diagonal,
                                                     const double* b, double* c) {
  if (kRows == 3 && diagonal) {
    for (int col = 0; col < 3; ++col) c[col] += a[4 * col] * b[col];
    return;
  }
  for (int col = 0; col < 3; ++col) {
    double sum = 0.0;
    for (int k = 0; k < kRows; ++k) sum += a[3 * k + col] * b[k];
    c[col] += sum;
  }
}
// c[0..kRows-1] += A b, A kRows x 3.
template <int kRows>
[[gnu::always_inline]] inline void AddTimes(const double* a, bool diagonal, const double* b,
                                            double* c) {
  if (kRows == 3 && diagonal) {
    for (int row = 0; row < 3; ++row) c[row] += a[4 * row] * b[row];
    return;
  }
  for (int row = 0; row < kRows; ++row) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += a[3 * row + k] * b[k];
    c[row] += sum;
  }
}
// C += A^T B, A and B kRows x 3, C 3 x 3 with row stride `stride`.
template <int kRows>
[[gnu::always_inline]] inline void AddTransposeProduct(const double* a, bool a_diagonal,
                                                       const double* b, bool b_diagonal, double* c,
                                                       int stride) {
  if (kRows == 3 && a_diagonal && b_diagonal) {
    for (int i = 0; i < 3; ++i) c[i * stride + i] += a[4 * i] * b[4 * i];
    return;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < kRows; ++k) sum += a[3 * k + i] * b[3 * k + j];
      c[i * stride + j] += sum;
    }
  }
}
// |r|^2 as Eigen reduces a vector of at most 3 (two lanes, then the third):
// ResidualBlock::Evaluate's squaredNorm.
template <int kRows>
[[gnu::always_inline]] inline double SquaredNorm(const double* r) {
  double sum = r[0] * r[0];
  for (int k = 1; k < kRows; ++k) sum += r[k] * r[k];
  return sum;
}

bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

class Minimizer {
 public:
  Minimizer(const std::vector<LmResidualBlock>& blocks, const LmResiduals& residuals,
            const std::vector<bool>& constant, const std::vector<Eigen::Vector3d>& x)
      : residuals_(residuals), user_x_(x) {
    Layout(blocks, constant);
    Order();
    PlaceJacobian();
    BuildNormalPattern();
  }

  LmSummary Run(const LmOptions& options, std::vector<Eigen::Vector3d>* x);

 private:
  void Layout(const std::vector<LmResidualBlock>& blocks, const std::vector<bool>& constant);
  void Order();
  void PlaceJacobian();
  void BuildNormalPattern();
  // The cost 1/2 sum r^2 at `state` and, when `jacobian` is set, the
  // residuals, the gradient J^T r and the Jacobian (ProgramEvaluator).
  bool Evaluate(const Eigen::VectorXd& state, bool jacobian, double* cost);
  // Squared column norms of the Jacobian (BlockSparseMatrix::SquaredColumnNorm).
  void SquaredColumnNorms(Eigen::VectorXd* norms) const;
  // Solves (J^T J + D^2) y = J^T r for y (SparseNormalCholeskySolver);
  // false if the factorization or y failed (an invalid step).
  bool SolveNormal(const Eigen::VectorXd& d, Eigen::VectorXd* y);

  const LmResiduals& residuals_;
  const std::vector<Eigen::Vector3d>& user_x_;  // The constant blocks' values.
  std::vector<Block> blocks_;
  int num_residuals_ = 0;
  int num_free_ = 0;                            // Parameter blocks not constant: the column blocks.
  std::vector<int> free_of_;                    // Per parameter block: its free index, or -1.
  std::vector<int> column_of_;                  // Per free index: its column block (Ceres' order).
  std::vector<int> parameter_at_;               // Per column block: its parameter block.
  std::vector<const double*> pass_parameters_;  // Per parameter block: its value in a pass.
  std::vector<double> jacobian_;
  Eigen::VectorXd residual_, gradient_, rhs_;  // rhs_: J^T r for the step.
  // J^T J + D^2, lower block triangle by rows, read as the upper triangle of
  // a column-major matrix, as Ceres hands it to Eigen.
  Eigen::SparseMatrix<double> normal_;
  std::vector<int> product_offsets_;      // Per (block, c1, c2 <= c1), Ceres' cursor order.
  std::vector<int> diagonal_offsets_;     // Per column block: its diagonal block.
  std::vector<int> row_nonzeros_;         // Per column block: entries in each of its rows.
  std::unique_ptr<SimplicialLdlt> ldlt_;  // Eigen's SimplicialLDLT, on normal_'s pattern.
};

void Minimizer::Layout(const std::vector<LmResidualBlock>& blocks,
                       const std::vector<bool>& constant) {
  if (constant.size() != user_x_.size()) {
    throw Error("Levenberg-Marquardt: one constant flag per parameter block is needed");
  }
  if (blocks.empty()) throw Error("Levenberg-Marquardt: no residual blocks");
  free_of_.assign(user_x_.size(), -1);
  for (size_t p = 0; p < user_x_.size(); ++p) {
    if (!constant[p]) free_of_[p] = num_free_++;
  }
  blocks_.reserve(blocks.size());
  for (const LmResidualBlock& in : blocks) {
    Block b;
    if (in.residuals < 1 || in.residuals > 3 || in.num_parameters < 1 || in.num_parameters > 3) {
      throw Error("Levenberg-Marquardt: a residual block needs 1-3 residuals on 1-3 blocks");
    }
    b.residuals = in.residuals;
    b.row = num_residuals_;
    num_residuals_ += in.residuals;
    b.num_parameters = in.num_parameters;
    for (int j = 0; j < in.num_parameters; ++j) {
      const int p = in.parameters[j];
      if (p < 0 || p >= static_cast<int>(user_x_.size())) {
        throw Error("Levenberg-Marquardt: a residual block names a missing parameter block");
      }
      for (int i = 0; i < j; ++i) {
        if (in.parameters[i] == p) throw Error("Levenberg-Marquardt: a repeated parameter block");
      }
      b.parameters[j] = p;
      b.cell_of[j] = constant[p] ? -1 : b.num_cells++;
    }
    if (b.num_cells == 0) {
      throw Error("Levenberg-Marquardt: a residual block has no free parameter block");
    }
    blocks_.push_back(b);
  }
}

// Ceres' preprocessor (reorder_program.cc, for EIGEN_SPARSE): Eigen's AMD on
// the block pattern of J^T J, the free blocks in the problem's order; new
// position i holds the block perm.indices()[i].
void Minimizer::Order() {
  std::vector<Eigen::Triplet<int>> triplets;
  for (size_t c = 0; c < blocks_.size(); ++c) {
    const Block& b = blocks_[c];
    for (int j = 0; j < b.num_parameters; ++j) {
      if (b.cell_of[j] >= 0) {
        triplets.emplace_back(static_cast<int>(c), free_of_[b.parameters[j]], 1);
      }
    }
  }
  Eigen::SparseMatrix<int> block_jacobian(static_cast<int>(blocks_.size()), num_free_);
  block_jacobian.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<int> block_hessian = block_jacobian.transpose() * block_jacobian;
  Eigen::AMDOrdering<int> amd;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation;
  amd(block_hessian, permutation);
  column_of_.resize(num_free_);
  for (int i = 0; i < num_free_; ++i) column_of_[permutation.indices()[i]] = i;
  parameter_at_.resize(num_free_);
  for (size_t p = 0; p < free_of_.size(); ++p) {
    if (free_of_[p] >= 0) parameter_at_[column_of_[free_of_[p]]] = static_cast<int>(p);
  }
}

void Minimizer::PlaceJacobian() {
  int values = 0;
  for (Block& b : blocks_) {
    for (int j = 0; j < b.num_parameters; ++j) {
      const int cell = b.cell_of[j];
      if (cell < 0) continue;
      b.cell_column[cell] = column_of_[free_of_[b.parameters[j]]];
      b.cell_values[cell] = values;
      values += 3 * b.residuals;
    }
    for (int c = 0; c < b.num_cells; ++c) b.sorted[c] = c;
    std::sort(b.sorted.begin(), b.sorted.begin() + b.num_cells,
              [&](int l, int r) { return b.cell_column[l] < b.cell_column[r]; });
  }
  jacobian_.assign(values, 0.0);
  residual_.setZero(num_residuals_);
  gradient_.setZero(3 * static_cast<Eigen::Index>(num_free_));
  rhs_.setZero(gradient_.size());
}

// InnerProductComputer's lower-triangular product with the regularizer's
// rows appended: per row block, its column blocks in ascending order, each
// a dense 3 x 3 block.
void Minimizer::BuildNormalPattern() {
  const int columns = num_free_;
  std::vector<std::vector<int>> pairs(columns);  // Per row block: its column blocks.
  for (const Block& b : blocks_) {
    for (int c1 = 0; c1 < b.num_cells; ++c1) {
      for (int c2 = 0; c2 <= c1; ++c2) {
        pairs[b.cell_column[b.sorted[c1]]].push_back(b.cell_column[b.sorted[c2]]);
      }
    }
  }
  for (int i = 0; i < columns; ++i) {
    pairs[i].push_back(i);
    std::sort(pairs[i].begin(), pairs[i].end());
    pairs[i].erase(std::unique(pairs[i].begin(), pairs[i].end()), pairs[i].end());
  }
  std::vector<int> block_start(columns);  // The first entry of each row block.
  row_nonzeros_.resize(columns);
  int nonzeros = 0;
  for (int i = 0; i < columns; ++i) {
    block_start[i] = nonzeros;
    row_nonzeros_[i] = 3 * static_cast<int>(pairs[i].size());
    nonzeros += 3 * row_nonzeros_[i];
  }
  const auto offset = [&](int row_block, int column_block) {
    const std::vector<int>& p = pairs[row_block];
    const int k = static_cast<int>(std::lower_bound(p.begin(), p.end(), column_block) - p.begin());
    return block_start[row_block] + 3 * k;
  };
  normal_.resize(3 * columns, 3 * columns);
  normal_.resizeNonZeros(nonzeros);
  int* outer = normal_.outerIndexPtr();
  int* inner = normal_.innerIndexPtr();
  outer[0] = 0;
  for (int i = 0; i < columns; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int row_start = block_start[i] + j * row_nonzeros_[i];
      outer[3 * i + j + 1] = row_start + row_nonzeros_[i];
      for (size_t k = 0; k < pairs[i].size(); ++k) {
        for (int l = 0; l < 3; ++l)
          inner[row_start + 3 * static_cast<int>(k) + l] = 3 * pairs[i][k] + l;
      }
    }
  }
  for (const Block& b : blocks_) {
    for (int c1 = 0; c1 < b.num_cells; ++c1) {
      for (int c2 = 0; c2 <= c1; ++c2) {
        product_offsets_.push_back(
            offset(b.cell_column[b.sorted[c1]], b.cell_column[b.sorted[c2]]));
      }
    }
  }
  diagonal_offsets_.resize(columns);
  for (int i = 0; i < columns; ++i) diagonal_offsets_[i] = offset(i, i);
  ldlt_ = std::make_unique<SimplicialLdlt>(normal_);
}

bool Minimizer::Evaluate(const Eigen::VectorXd& state, bool jacobian, double* cost) {
  if (jacobian) gradient_.setZero();
  pass_parameters_.resize(user_x_.size());
  for (size_t p = 0; p < user_x_.size(); ++p) {
    pass_parameters_[p] =
        free_of_[p] < 0 ? user_x_[p].data() : state.data() + 3 * column_of_[free_of_[p]];
  }
  residuals_.BeginPass(pass_parameters_.data(), jacobian);
  double sum = 0.0;
  double scratch[3];
  bool ok = true;
  for (Block& b : blocks_) {
    const double* parameters[3];
    double* jacobians[3];
    for (int j = 0; j < b.num_parameters; ++j) {
      const int cell = b.cell_of[j];
      parameters[j] =
          cell < 0 ? user_x_[b.parameters[j]].data() : state.data() + 3 * b.cell_column[cell];
      jacobians[j] = cell < 0 ? nullptr : jacobian_.data() + b.cell_values[cell];
    }
    double* r = jacobian ? residual_.data() + b.row : scratch;
    if (!residuals_.Evaluate(static_cast<int>(&b - blocks_.data()), parameters, r,
                             jacobian ? jacobians : nullptr)) {
      return false;
    }
    WithRows(b.residuals, [&](auto rows) {
      if (!AllFinite(r, rows)) {
        ok = false;
        return;
      }
      sum += 0.5 * SquaredNorm<rows>(r);
      if (!jacobian) return;
      for (int j = 0; j < b.num_parameters; ++j) {
        const int cell = b.cell_of[j];
        if (cell < 0) continue;
        if (!AllFinite(jacobians[j], 3 * rows)) {
          ok = false;
          return;
        }
        b.diagonal[cell] = rows == 3 && Diagonal(jacobians[j]);
        AddTransposeTimes<rows>(jacobians[j], b.diagonal[cell], r,
                                gradient_.data() + 3 * b.cell_column[cell]);
      }
    });
    if (!ok) return false;
  }
  *cost = 0.0 + sum;
  return true;
}

void Minimizer::SquaredColumnNorms(Eigen::VectorXd* norms) const {
  norms->setZero(gradient_.size());
  for (const Block& b : blocks_) {
    WithRows(b.residuals, [&](auto rows) {
      for (int c = 0; c < b.num_cells; ++c) {
        const double* a = jacobian_.data() + b.cell_values[c];
        double* n = norms->data() + 3 * b.cell_column[c];
        for (int col = 0; col < 3; ++col) {
          if (b.diagonal[c]) {
            n[col] += a[4 * col] * a[4 * col];
            continue;
          }
          double s = a[col] * a[col];
          for (int k = 1; k < rows; ++k) s += a[3 * k + col] * a[3 * k + col];
          n[col] += s;
        }
      }
    });
  }
}

bool Minimizer::SolveNormal(const Eigen::VectorXd& d, Eigen::VectorXd* y) {
  rhs_.setZero();
  double* values = normal_.valuePtr();
  std::fill(values, values + normal_.nonZeros(), 0.0);
  int cursor = 0;
  for (const Block& b : blocks_) {
    WithRows(b.residuals, [&](auto rows) {
      for (int s = 0; s < b.num_cells; ++s) {
        const int c = b.sorted[s];
        AddTransposeTimes<rows>(jacobian_.data() + b.cell_values[c], b.diagonal[c],
                                residual_.data() + b.row, rhs_.data() + 3 * b.cell_column[c]);
      }
      for (int c1 = 0; c1 < b.num_cells; ++c1) {
        const int cell1 = b.sorted[c1];
        const int stride = row_nonzeros_[b.cell_column[cell1]];
        for (int c2 = 0; c2 <= c1; ++c2, ++cursor) {
          const int cell2 = b.sorted[c2];
          AddTransposeProduct<rows>(jacobian_.data() + b.cell_values[cell1], b.diagonal[cell1],
                                    jacobian_.data() + b.cell_values[cell2], b.diagonal[cell2],
                                    values + product_offsets_[cursor], stride);
        }
      }
    });
  }
  // The regularizer's rows, diag(D) per column block: only the diagonal
  // gains (0 + D^2; the other entries add exact zeros).
  for (size_t i = 0; i < diagonal_offsets_.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double dk = d[3 * static_cast<Eigen::Index>(i) + k];
      values[diagonal_offsets_[i] + k * row_nonzeros_[i] + k] += dk * dk;
    }
  }
  if (!ldlt_->Factorize(normal_)) return false;
  ldlt_->Solve(rhs_, y);
  return y->allFinite();
}

LmSummary Minimizer::Run(const LmOptions& options, std::vector<Eigen::Vector3d>* x_io) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index n = gradient_.size();
  Eigen::VectorXd x(n);
  for (int i = 0; i < num_free_; ++i) x.segment<3>(3 * i) = user_x_[parameter_at_[i]];

  // TrustRegionMinimizer::EvaluateGradientAndJacobian: the cost, residuals,
  // gradient and Jacobian at x, the Jacobian scaled by the first one's
  // column norms; and |x - Plus(x, -g)|_inf.
  double x_cost = 0.0, gradient_max_norm = 0.0;
  Eigen::VectorXd scaling(n);
  const auto evaluate_at_x = [&](bool first) {
    if (!Evaluate(x, true, &x_cost)) return false;
    if (first) {
      SquaredColumnNorms(&scaling);
      for (Eigen::Index i = 0; i < n; ++i) scaling[i] = 1.0 / (1.0 + std::sqrt(scaling[i]));
    }
    for (const Block& b : blocks_) {
      WithRows(b.residuals, [&](auto rows) {
        for (int c = 0; c < b.num_cells; ++c) {
          double* a = jacobian_.data() + b.cell_values[c];
          const double* column_scale = scaling.data() + 3 * b.cell_column[c];
          for (int k = 0; k < rows; ++k) {
            for (int col = 0; col < 3; ++col) a[3 * k + col] *= column_scale[col];
          }
        }
      });
    }
    const Eigen::VectorXd negative_gradient = -gradient_;
    const Eigen::VectorXd projected = x + negative_gradient;
    gradient_max_norm = (x - projected).lpNorm<Eigen::Infinity>();
    return true;
  };

  LmSummary s;
  int recorded = 0;  // Ceres' iterations.size().
  double minimum_cost = std::numeric_limits<double>::max();
  Eigen::VectorXd best = x;
  bool successful = true;
  double radius = kInitialRadius, decrease_factor = 2.0;
  bool reuse_diagonal = false;
  // Ends the solve: the best point into x_io unless it failed.
  const auto finish = [&](const char* termination) {
    s.iterations = recorded - 1;
    s.termination = termination;
    s.converged = s.termination == "CONVERGENCE";
    if (s.termination != "FAILURE") {
      for (int i = 0; i < num_free_; ++i) (*x_io)[parameter_at_[i]] = best.segment<3>(3 * i);
    }
    return s;
  };
  // FinalizeIterationAndCheckIfMinimizerCanContinue, with the iteration's
  // cost: nullptr to go on, else the termination.
  const auto record = [&](int iteration, double cost) -> const char* {
    ++recorded;
    s.final_cost = std::min(s.final_cost, cost);
    if (successful && x_cost < minimum_cost) {
      minimum_cost = x_cost;
      best = x;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
        options.max_time_s) {
      return "NO_CONVERGENCE";
    }
    if (iteration >= options.max_iterations) return "NO_CONVERGENCE";
    if (successful && gradient_max_norm <= kGradientTolerance) return "CONVERGENCE";
    if (radius <= kMinRadius) return "CONVERGENCE";
    return nullptr;
  };

  if (!evaluate_at_x(true)) {
    s.initial_cost = s.final_cost = -1.0;  // Ceres' summary, unset.
    return finish("FAILURE");
  }
  s.initial_cost = s.final_cost = x_cost;
  double x_norm = -1.0;  // As Ceres: set at the first accepted step.
  // TrustRegionStepEvaluator, without non-monotonic steps.
  double current_cost = x_cost, reference_cost = x_cost, evaluator_minimum = x_cost;
  double candidate_reference = x_cost;
  double accumulated_reference = 0.0, accumulated_candidate = 0.0;
  int invalid_steps = 0;
  Eigen::VectorXd diagonal(n), lm_diagonal(n), y(n), step(n), delta(n), candidate(n);
  Eigen::VectorXd model(num_residuals_);
  const char* stop = record(0, x_cost);
  for (int iteration = 1; stop == nullptr; ++iteration) {
    // LevenbergMarquardtStrategy::ComputeStep.
    if (!reuse_diagonal) {
      SquaredColumnNorms(&diagonal);
      for (Eigen::Index i = 0; i < n; ++i) {
        diagonal[i] = std::min(std::max(diagonal[i], kMinDiagonal), kMaxDiagonal);
      }
    }
    lm_diagonal = (diagonal / radius).array().sqrt();
    const bool solved = SolveNormal(lm_diagonal, &y);
    reuse_diagonal = true;
    double model_cost_change = 0.0;
    if (solved) {
      step = y * -1.0;
      model.setZero();
      for (const Block& b : blocks_) {
        WithRows(b.residuals, [&](auto rows) {
          for (int c = 0; c < b.num_cells; ++c) {
            const int cell = b.sorted[c];
            AddTimes<rows>(jacobian_.data() + b.cell_values[cell], b.diagonal[cell],
                           step.data() + 3 * b.cell_column[cell], model.data() + b.row);
          }
        });
      }
      model_cost_change = -model.dot(residual_ + model / 2.0);
    }
    if (!(solved && model_cost_change > 0.0)) {
      // HandleInvalidStep; StepIsInvalid is StepRejected(0).
      if (++invalid_steps >= kMaxConsecutiveInvalidSteps) return finish("FAILURE");
      radius = radius / decrease_factor;
      decrease_factor *= 2.0;
      successful = false;
      stop = record(iteration, x_cost);
      continue;
    }
    delta = (step.array() * scaling.array()).matrix();
    invalid_steps = 0;
    candidate = x + delta;
    double candidate_cost;
    if (!Evaluate(candidate, false, &candidate_cost)) {
      candidate_cost = std::numeric_limits<double>::max();
    }
    const double step_norm = (x - candidate).norm();
    if (step_norm <= kParameterTolerance * (x_norm + kParameterTolerance)) {
      return finish("CONVERGENCE");
    }
    if (std::fabs(x_cost - candidate_cost) <= options.function_tolerance * x_cost) {
      return finish("CONVERGENCE");
    }
    double relative_decrease = std::numeric_limits<double>::lowest();
    if (candidate_cost < std::numeric_limits<double>::max()) {
      relative_decrease =
          std::max((current_cost - candidate_cost) / model_cost_change,
                   (reference_cost - candidate_cost) / (accumulated_reference + model_cost_change));
    }
    if (relative_decrease > kMinRelativeDecrease) {
      // HandleSuccessfulStep.
      x = candidate;
      x_norm = x.norm();
      if (!evaluate_at_x(false)) return finish("FAILURE");
      successful = true;
      radius = radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * relative_decrease - 1.0, 3));
      radius = std::min(kMaxRadius, radius);
      decrease_factor = 2.0;
      reuse_diagonal = false;
      // TrustRegionStepEvaluator::StepAccepted.
      current_cost = candidate_cost;
      accumulated_candidate += model_cost_change;
      accumulated_reference += model_cost_change;
      // With no non-monotonic steps allowed, the reference moves with
      // every new minimum (the consecutive count is back at 0).
      if (current_cost < evaluator_minimum) {
        evaluator_minimum = current_cost;
        candidate_reference = current_cost;
        accumulated_candidate = 0.0;
        reference_cost = candidate_reference;
        accumulated_reference = accumulated_candidate;
      } else if (current_cost > candidate_reference) {
        candidate_reference = current_cost;
        accumulated_candidate = 0.0;
      }
      stop = record(iteration, x_cost);
    } else {
      // StepRejected.
      successful = false;
      radius = radius / decrease_factor;
      decrease_factor *= 2.0;
      stop = record(iteration, candidate_cost);
    }
  }
  return finish(stop);
}

}  // namespace

LmSummary MinimizeLikeCeres(const std::vector<LmResidualBlock>& blocks,
                            const LmResiduals& residuals, const std::vector<bool>& constant,
                            const LmOptions& options, std::vector<Eigen::Vector3d>* x) {
  Minimizer minimizer(blocks, residuals, constant, *x);
  return minimizer.Run(options, x);
}

}  // namespace eva::internal
