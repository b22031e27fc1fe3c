// The windowed smoother's block-banded Levenberg-Marquardt (engine/fit/banded_lm.h).
#include "engine/fit/banded_lm.h"

#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace panopose {
namespace {

BlockBandedMatrix RandomBanded(int n, int bs, int w, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  // A = J^T J + 0.1 I with J's rows touching blocks within w of each other.
  BlockBandedMatrix a(n, bs, w);
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - w);
    Eigen::MatrixXd j(2 * bs, (i - lo + 1) * bs);
    for (int r = 0; r < j.rows(); ++r)
      for (int c = 0; c < j.cols(); ++c) j(r, c) = g(rng);
    const Eigen::MatrixXd jtj = j.transpose() * j;
    for (int p = lo; p <= i; ++p)
      for (int q = lo; q <= p; ++q) a.block(p, p - q) += jtj.block((p - lo) * bs, (q - lo) * bs, bs, bs);
  }
  for (int i = 0; i < n; ++i) a.block(i, 0) += 0.1 * Eigen::MatrixXd::Identity(bs, bs);
  return a;
}

TEST(BlockBandedMatrix, SolveMatchesDenseCholesky) {
  for (int w : {0, 1, 2, 3}) {
    const BlockBandedMatrix a = RandomBanded(9, 5, w, 7 + w);
    const Eigen::MatrixXd dense = a.ToDense();
    ASSERT_NEAR((dense - dense.transpose()).norm(), 0.0, 1e-12);
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(45, -1.0, 2.0);
    const Eigen::VectorXd want = dense.llt().solve(b);
    ASSERT_TRUE(a.Solve(&b)) << w;
    EXPECT_LT((b - want).norm(), 1e-9 * want.norm()) << "bandwidth " << w;
  }
}

TEST(BlockBandedMatrix, RefusesAnIndefiniteMatrix) {
  BlockBandedMatrix a = RandomBanded(4, 3, 1, 3);
  a.block(2, 0)(1, 1) = -50.0;
  Eigen::VectorXd b = Eigen::VectorXd::Ones(12);
  EXPECT_FALSE(a.Solve(&b));
}

// A nonlinear chain: each frame i has 3 unknowns fitted to noisy data through a
// nonlinear model, and a second-difference smoothness term couples frames i-2..i.
struct DataTerm {
  explicit DataTerm(Eigen::Vector3d y) : y_(std::move(y)) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = sin(x[0]) + x[1] * x[1] - T(y_[0]);
    r[1] = x[1] * x[2] - T(y_[1]);
    r[2] = exp(0.3 * x[2]) + x[0] - T(y_[2]);
    r[3] = 0.1 * x[0];
    return true;
  }
  Eigen::Vector3d y_;
};
struct SecondDifference {
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = 2.0 * (a[k] - 2.0 * b[k] + c[k]);
    r[3] = 0.5 * (c[0] * c[1] - b[0] * b[1]);
    return true;
  }
};

struct Reordered {
  template <typename T>
  bool operator()(const T* c, const T* a, const T* b, T* r) const {
    return SecondDifference{}(a, b, c, r);
  }
};

TEST(SolveBandedLm, MatchesCeresOnANonlinearChain) {
  const int n = 12;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<Eigen::Vector3d> ys;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x(0.3 + 0.05 * i, 0.8 - 0.02 * i, 0.1 * i);
    ys.emplace_back(std::sin(x[0]) + x[1] * x[1] + g(rng), x[1] * x[2] + g(rng), std::exp(0.3 * x[2]) + x[0] + g(rng));
  }
  BandedProblem banded(n, 3);
  std::vector<double> xb(3 * n, 0.5), xc = xb;
  ceres::Problem cp;
  for (int i = 0; i < n; ++i) {
    banded.AddResidualBlock(std::make_unique<ceres::AutoDiffCostFunction<DataTerm, 4, 3>>(new DataTerm(ys[i])), {i});
    cp.AddResidualBlock(new ceres::AutoDiffCostFunction<DataTerm, 4, 3>(new DataTerm(ys[i])), nullptr, &xc[3 * i]);
    if (i >= 2) {
      // Blocks given out of order on purpose (c, a, b): the solver sorts them.
      banded.AddResidualBlock(std::make_unique<ceres::AutoDiffCostFunction<Reordered, 4, 3, 3, 3>>(new Reordered),
                              {i, i - 2, i - 1});
      cp.AddResidualBlock(new ceres::AutoDiffCostFunction<SecondDifference, 4, 3, 3, 3>(new SecondDifference),
                          nullptr, &xc[3 * (i - 2)], &xc[3 * (i - 1)], &xc[3 * i]);
    }
  }
  EXPECT_EQ(banded.bandwidth(), 2);
  BandedLmOptions lo;
  lo.max_iterations = 50;
  lo.function_tolerance = 1e-12;
  const double start = banded.Cost(xb);
  const BandedLmSummary s = SolveBandedLm(banded, lo, &xb);
  ASSERT_TRUE(s.usable);
  EXPECT_NEAR(s.initial_cost, start, 1e-12);
  EXPECT_LT(s.final_cost, 0.1 * start);
  EXPECT_NEAR(banded.Cost(xb), s.final_cost, 1e-12);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = 50;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &cp, &cs);
  ASSERT_TRUE(cs.IsSolutionUsable());
  EXPECT_NEAR(s.final_cost, cs.final_cost, 1e-9 * cs.final_cost + 1e-12);
  for (int k = 0; k < 3 * n; ++k) EXPECT_NEAR(xb[k], xc[k], 1e-5) << k;
}

TEST(SolveBandedLm, StopsAtTheIterationLimitAndNeverWorsens) {
  BandedProblem p(3, 3);
  for (int i = 0; i < 3; ++i)
    p.AddResidualBlock(std::make_unique<ceres::AutoDiffCostFunction<DataTerm, 4, 3>>(
                           new DataTerm(Eigen::Vector3d(1.2, -0.4, 2.0 + i))),
                       {i});
  std::vector<double> x(9, 0.1);
  BandedLmOptions lo;
  lo.max_iterations = 2;
  const BandedLmSummary s = SolveBandedLm(p, lo, &x);
  EXPECT_LE(s.iterations, 2);
  EXPECT_LE(s.final_cost, s.initial_cost);
  EXPECT_NEAR(p.Cost(x), s.final_cost, 1e-12);
}

TEST(BandedProblem, RejectsMalformedResidualBlocks) {
  BandedProblem p(4, 3);
  auto data = [] { return std::make_unique<ceres::AutoDiffCostFunction<DataTerm, 4, 3>>(new DataTerm({0, 0, 0})); };
  EXPECT_THROW(p.AddResidualBlock(data(), {4}), std::invalid_argument);        // out of range
  EXPECT_THROW(p.AddResidualBlock(data(), {0, 1}), std::invalid_argument);     // block count
  EXPECT_THROW(p.AddResidualBlock(nullptr, {0}), std::invalid_argument);
  EXPECT_THROW(p.AddResidualBlock(std::make_unique<ceres::AutoDiffCostFunction<SecondDifference, 4, 3, 3, 3>>(
                                      new SecondDifference),
                                  {1, 1, 2}),
               std::invalid_argument);  // a block twice
  BandedProblem q(2, 4);
  EXPECT_THROW(q.AddResidualBlock(data(), {0}), std::invalid_argument);  // block size 3 vs 4
  EXPECT_THROW(BandedProblem(0, 3), std::invalid_argument);
}

}  // namespace
}  // namespace panopose
