// Levenberg-Marquardt for least-squares problems whose parameter blocks form a chain
// (one block per frame, all the same size) and whose residual blocks each touch
// blocks no more than `bandwidth` apart: the windowed smoother's problem
// (docs/fitting.md "Windowed smoother"). Ours, not the paper's.
//
// Why not ceres::Solve: with 57-parameter frames and temporal residuals spanning three
// frames, Ceres's SPARSE_NORMAL_CHOLESKY spends over half its time forming J^T J
// (InnerProductComputer treats every Jacobian block as dense). Here J^T J is formed
// row by row over each row's non-zero entries (a projected joint depends only on the
// root and the bones above it, about a third of a frame's parameters), and the
// normal equations, block-banded, are solved by a block-banded Cholesky
// factorisation whose cost is linear in the number of frames.
//
// The residual blocks are ordinary ceres::CostFunction objects (same Evaluate
// contract: row-major Jacobians, one per parameter block), so the same cost
// functions serve both solvers and a test compares the two.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

namespace panopose {

class BandedProblem {
 public:
  BandedProblem(int num_blocks, int block_size);

  // `blocks`: the chain indices of the cost's parameter blocks, in the cost's order;
  // each of the cost's parameter block sizes must equal block_size().
  void AddResidualBlock(std::unique_ptr<ceres::CostFunction> cost, std::vector<int> blocks);

  int num_blocks() const { return num_blocks_; }
  int block_size() const { return block_size_; }
  int bandwidth() const { return bandwidth_; }  // max |block a - block b| within a cost

  // 0.5 * sum of squared residuals at x (num_blocks * block_size values), or a
  // negative value when a cost fails to evaluate or gives a non-finite residual.
  double Cost(const std::vector<double>& x) const;

  struct Term {
    std::unique_ptr<ceres::CostFunction> cost;
    std::vector<int> blocks;
  };
  const std::vector<Term>& terms() const { return terms_; }

 private:
  int num_blocks_, block_size_, bandwidth_ = 0;
  std::vector<Term> terms_;
};

// A symmetric positive-definite block-banded matrix: block (i, i - d) for d in
// [0, bandwidth] (the lower triangle of the band).
class BlockBandedMatrix {
 public:
  BlockBandedMatrix(int num_blocks, int block_size, int bandwidth);
  void SetZero();
  Eigen::MatrixXd& block(int i, int d) { return blocks_[static_cast<size_t>(i) * (bandwidth_ + 1) + d]; }
  const Eigen::MatrixXd& block(int i, int d) const { return blocks_[static_cast<size_t>(i) * (bandwidth_ + 1) + d]; }
  int num_blocks() const { return num_blocks_; }
  int block_size() const { return block_size_; }
  int bandwidth() const { return bandwidth_; }
  Eigen::MatrixXd ToDense() const;  // the full symmetric matrix (tests)

  // Solves A x = b in place by block-banded Cholesky (A = L L^T, L with the same
  // band). Returns false when A is not positive definite.
  // The factor is kept in a workspace between calls (one matrix per thread).
  bool Solve(Eigen::VectorXd* b) const;

 private:
  int num_blocks_, block_size_, bandwidth_;
  std::vector<Eigen::MatrixXd> blocks_;
  mutable std::vector<Eigen::MatrixXd> factor_;
};

struct BandedLmOptions {
  int max_iterations = 10;
  double function_tolerance = 1e-6;  // stop when |cost change| / cost falls below it
  double initial_trust_region_radius = 1e4;  // Ceres's default: mu = 1 / radius
};

struct BandedLmSummary {
  int iterations = 0;           // steps tried, accepted or not
  int successful_steps = 0;
  double initial_cost = 0, final_cost = 0;
  bool usable = false;          // x holds a finite point no worse than the start
  std::string message;
};

// Minimises the problem from x (in/out), Ceres-style LM: (J^T J + D / radius) dx =
// -J^T r with D the diagonal of J^T J clamped to [1e-6, 1e32], the radius updated
// by Nielsen's rule from the ratio of actual to predicted decrease.
BandedLmSummary SolveBandedLm(const BandedProblem& problem, const BandedLmOptions& options, std::vector<double>* x);

}  // namespace panopose
