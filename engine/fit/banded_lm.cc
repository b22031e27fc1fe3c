#include "engine/fit/banded_lm.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace panopose {

BandedProblem::BandedProblem(int num_blocks, int block_size) : num_blocks_(num_blocks), block_size_(block_size) {
  if (num_blocks < 1 || block_size < 1) throw std::invalid_argument("BandedProblem: empty problem");
}

void BandedProblem::AddResidualBlock(std::unique_ptr<ceres::CostFunction> cost, std::vector<int> blocks) {
  if (!cost || blocks.empty()) throw std::invalid_argument("BandedProblem: a residual block needs a cost and blocks");
  const auto& sizes = cost->parameter_block_sizes();
  if (sizes.size() != blocks.size())
    throw std::invalid_argument("BandedProblem: the cost has " + std::to_string(sizes.size()) +
                                " parameter blocks, given " + std::to_string(blocks.size()));
  for (size_t k = 0; k < blocks.size(); ++k) {
    if (sizes[k] != block_size_) throw std::invalid_argument("BandedProblem: parameter block of the wrong size");
    if (blocks[k] < 0 || blocks[k] >= num_blocks_) throw std::invalid_argument("BandedProblem: block out of range");
    for (size_t l = 0; l < k; ++l)
      if (blocks[l] == blocks[k]) throw std::invalid_argument("BandedProblem: a block given twice");
  }
  const auto [lo, hi] = std::minmax_element(blocks.begin(), blocks.end());
  bandwidth_ = std::max(bandwidth_, *hi - *lo);
  terms_.push_back({std::move(cost), std::move(blocks)});
}

namespace {

// Residuals (and optionally Jacobians) of one term at x; false on failure or a
// non-finite residual.
struct TermScratch {
  std::vector<double> residuals, jac;
  std::vector<const double*> params;
  std::vector<double*> jac_ptrs;
};

bool EvaluateTerm(const BandedProblem::Term& t, int bs, const double* x, bool jacobians, TermScratch* s) {
  const int nr = t.cost->num_residuals();
  const int nb = static_cast<int>(t.blocks.size());
  s->residuals.resize(nr);
  s->params.resize(nb);
  for (int k = 0; k < nb; ++k) s->params[k] = x + static_cast<size_t>(t.blocks[k]) * bs;
  double** jp = nullptr;
  if (jacobians) {
    s->jac.resize(static_cast<size_t>(nb) * nr * bs);
    s->jac_ptrs.resize(nb);
    for (int k = 0; k < nb; ++k) s->jac_ptrs[k] = s->jac.data() + static_cast<size_t>(k) * nr * bs;
    jp = s->jac_ptrs.data();
  }
  if (!t.cost->Evaluate(s->params.data(), s->residuals.data(), jp)) return false;
  for (double r : s->residuals)
    if (!std::isfinite(r)) return false;
  return true;
}

double SquaredNorm(const std::vector<double>& v) {
  double s = 0;
  for (double a : v) s += a * a;
  return s;
}

double CostWith(const BandedProblem& p, const std::vector<double>& x, TermScratch* s) {
  double c = 0;
  for (const BandedProblem::Term& t : p.terms()) {
    if (!EvaluateTerm(t, p.block_size(), x.data(), false, s)) return -1.0;
    c += SquaredNorm(s->residuals);
  }
  return 0.5 * c;
}

}  // namespace

double BandedProblem::Cost(const std::vector<double>& x) const {
  TermScratch s;
  return CostWith(*this, x, &s);
}

BlockBandedMatrix::BlockBandedMatrix(int num_blocks, int block_size, int bandwidth)
    : num_blocks_(num_blocks), block_size_(block_size), bandwidth_(bandwidth),
      blocks_(static_cast<size_t>(num_blocks) * (bandwidth + 1), Eigen::MatrixXd::Zero(block_size, block_size)) {}

void BlockBandedMatrix::SetZero() {
  for (auto& b : blocks_) b.setZero();
}

Eigen::MatrixXd BlockBandedMatrix::ToDense() const {
  const int bs = block_size_;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(num_blocks_ * bs, num_blocks_ * bs);
  for (int i = 0; i < num_blocks_; ++i)
    for (int d = 0; d <= bandwidth_ && d <= i; ++d) {
      a.block((i)*bs, (i - d) * bs, bs, bs) = block(i, d);
      if (d > 0) a.block((i - d) * bs, i * bs, bs, bs) = block(i, d).transpose();
    }
  return a;
}

bool BlockBandedMatrix::Solve(Eigen::VectorXd* b) const {
  const int n = num_blocks_, w = bandwidth_, bs = block_size_;
  if (b->size() != static_cast<Eigen::Index>(n) * bs) throw std::invalid_argument("BlockBandedMatrix::Solve: size");
  // L(i, i - d), same layout as the matrix; kept between calls (same shapes).
  std::vector<Eigen::MatrixXd>& l = factor_;
  l.resize(static_cast<size_t>(n) * (w + 1));
  auto L = [&](int i, int j) -> Eigen::MatrixXd& { return l[static_cast<size_t>(i) * (w + 1) + (i - j)]; };
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - w); j <= i; ++j) {
      Eigen::MatrixXd& s = L(i, j);
      s = block(i, i - j);
      if (j < i) {
        for (int k = std::max(0, i - w); k < j; ++k) s.noalias() -= L(i, k) * L(j, k).transpose();
        // L(i, j) L(j, j)^T = s  ->  L(i, j) = s L(j, j)^-T.
        L(j, j).triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(s);
      } else {
        for (int k = std::max(0, i - w); k < i; ++k) s.selfadjointView<Eigen::Lower>().rankUpdate(L(i, k), -1.0);
        Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(s);  // in place: s becomes L(i, i)
        if (llt.info() != Eigen::Success) return false;
      }
    }
  }
  // Forward: L y = b.
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd r = b->segment(static_cast<Eigen::Index>(i) * bs, bs);
    for (int k = std::max(0, i - w); k < i; ++k) r.noalias() -= L(i, k) * b->segment(static_cast<Eigen::Index>(k) * bs, bs);
    b->segment(static_cast<Eigen::Index>(i) * bs, bs) = L(i, i).triangularView<Eigen::Lower>().solve(r);
  }
  // Backward: L^T x = y.
  for (int i = n - 1; i >= 0; --i) {
    Eigen::VectorXd r = b->segment(static_cast<Eigen::Index>(i) * bs, bs);
    for (int k = i + 1; k <= std::min(n - 1, i + w); ++k)
      r.noalias() -= L(k, i).transpose() * b->segment(static_cast<Eigen::Index>(k) * bs, bs);
    b->segment(static_cast<Eigen::Index>(i) * bs, bs) = L(i, i).triangularView<Eigen::Lower>().transpose().solve(r);
  }
  for (Eigen::Index i = 0; i < b->size(); ++i)
    if (!std::isfinite((*b)[i])) return false;
  return true;
}

namespace {

// Buffers reused across one solve's linearisations and cost evaluations (a fresh
// allocation per call cost more than the arithmetic on small problems).
struct Workspace {
  TermScratch s;
  struct Nz {
    int col;
    double v;
  };
  std::vector<Nz> nz;
  std::vector<int> seg_begin, seg_block;  // per row: runs of nz in one block, ascending block
  std::vector<int> order;
};

// J^T J (lower band) and g = J^T r at x; returns 0.5 |r|^2, or < 0 on failure.
// Each residual row is walked over its non-zero Jacobian entries only.
double Linearise(const BandedProblem& p, const std::vector<double>& x, BlockBandedMatrix* h, Eigen::VectorXd* g,
                 Workspace* ws) {
  const int bs = p.block_size();
  h->SetZero();
  g->setZero(static_cast<Eigen::Index>(p.num_blocks()) * bs);
  TermScratch& s = ws->s;
  double cost = 0;
  auto& nz = ws->nz;
  auto& seg_begin = ws->seg_begin;
  auto& seg_block = ws->seg_block;
  auto& order = ws->order;
  for (const BandedProblem::Term& t : p.terms()) {
    if (!EvaluateTerm(t, bs, x.data(), true, &s)) return -1.0;
    cost += SquaredNorm(s.residuals);
    const int nr = t.cost->num_residuals();
    const int nb = static_cast<int>(t.blocks.size());
    order.resize(nb);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return t.blocks[a] < t.blocks[b]; });
    for (int r = 0; r < nr; ++r) {
      nz.clear();
      seg_begin.clear();
      seg_block.clear();
      for (int k : order) {
        const double* row = s.jac.data() + (static_cast<size_t>(k) * nr + r) * bs;
        const int before = static_cast<int>(nz.size());
        for (int c = 0; c < bs; ++c)
          if (row[c] != 0.0) nz.push_back({c, row[c]});
        if (static_cast<int>(nz.size()) > before) {
          seg_begin.push_back(before);
          seg_block.push_back(t.blocks[k]);
        }
      }
      seg_begin.push_back(static_cast<int>(nz.size()));
      const double res = s.residuals[r];
      const int nseg = static_cast<int>(seg_block.size());
      for (int a = 0; a < nseg; ++a) {
        const int ga = seg_block[a];
        for (int i = seg_begin[a]; i < seg_begin[a + 1]; ++i)
          (*g)[static_cast<Eigen::Index>(ga) * bs + nz[i].col] += nz[i].v * res;
        for (int b = 0; b <= a; ++b) {
          const int gb = seg_block[b];
          double* m = h->block(ga, ga - gb).data();  // column-major bs x bs
          for (int i = seg_begin[a]; i < seg_begin[a + 1]; ++i) {
            const double vi = nz[i].v;
            const int ci = nz[i].col;
            const int jend = (a == b) ? i + 1 : seg_begin[b + 1];
            for (int j = seg_begin[b]; j < jend; ++j) m[static_cast<size_t>(nz[j].col) * bs + ci] += vi * nz[j].v;
          }
        }
      }
    }
  }
  // Diagonal blocks were filled in their lower triangle only.
  for (int i = 0; i < p.num_blocks(); ++i) {
    Eigen::MatrixXd& d = h->block(i, 0);
    d.triangularView<Eigen::StrictlyUpper>() = d.transpose();
  }
  return 0.5 * cost;
}

}  // namespace

BandedLmSummary SolveBandedLm(const BandedProblem& problem, const BandedLmOptions& options, std::vector<double>* x) {
  BandedLmSummary sum;
  const int bs = problem.block_size(), n = problem.num_blocks(), w = problem.bandwidth();
  const Eigen::Index dim = static_cast<Eigen::Index>(n) * bs;
  if (static_cast<Eigen::Index>(x->size()) != dim) throw std::invalid_argument("SolveBandedLm: x has the wrong size");
  BlockBandedMatrix h(n, bs, w), a(n, bs, w);
  Eigen::VectorXd g, dx;
  Workspace ws;
  double cost = Linearise(problem, *x, &h, &g, &ws);
  sum.initial_cost = sum.final_cost = cost;
  if (cost < 0) {
    sum.message = "the cost cannot be evaluated at the start";
    return sum;
  }
  sum.usable = true;
  double radius = options.initial_trust_region_radius, decrease_factor = 2.0;
  std::vector<double> trial(x->size());
  while (sum.iterations < options.max_iterations) {
    ++sum.iterations;
    // (J^T J + D / radius) dx = -g.
    for (int i = 0; i < n; ++i)
      for (int d = 0; d <= w && d <= i; ++d) a.block(i, d) = h.block(i, d);
    for (int i = 0; i < n; ++i) {
      Eigen::MatrixXd& blk = a.block(i, 0);
      for (int c = 0; c < bs; ++c) blk(c, c) += std::clamp(h.block(i, 0)(c, c), 1e-6, 1e32) / radius;
    }
    dx = -g;
    const bool solved = a.Solve(&dx);
    double new_cost = -1.0;
    double model_decrease = 0.0;
    if (solved) {
      // Predicted decrease of 0.5 |r + J dx|^2: -(g^T dx + 0.5 dx^T J^T J dx).
      Eigen::VectorXd hdx = Eigen::VectorXd::Zero(dim);
      for (int i = 0; i < n; ++i)
        for (int d = 0; d <= w && d <= i; ++d) {
          const int j = i - d;
          hdx.segment(static_cast<Eigen::Index>(i) * bs, bs) += h.block(i, d) * dx.segment(static_cast<Eigen::Index>(j) * bs, bs);
          if (d > 0)
            hdx.segment(static_cast<Eigen::Index>(j) * bs, bs) +=
                h.block(i, d).transpose() * dx.segment(static_cast<Eigen::Index>(i) * bs, bs);
        }
      model_decrease = -(g.dot(dx) + 0.5 * dx.dot(hdx));
      for (Eigen::Index k = 0; k < dim; ++k) trial[k] = (*x)[k] + dx[k];
      new_cost = CostWith(problem, trial, &ws.s);
    }
    const double rho = (solved && new_cost >= 0 && model_decrease > 0) ? (cost - new_cost) / model_decrease : -1.0;
    if (rho > 1e-3) {
      const double change = cost - new_cost;
      x->swap(trial);
      ++sum.successful_steps;
      radius /= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      decrease_factor = 2.0;
      const double lin = Linearise(problem, *x, &h, &g, &ws);
      if (lin < 0) {  // cannot happen after a successful Cost(), but never keep a bad state
        sum.message = "the Jacobian cannot be evaluated";
        break;
      }
      cost = lin;
      if (change <= options.function_tolerance * std::max(cost + change, 1e-300)) {
        sum.message = "function tolerance reached";
        break;
      }
    } else {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      if (radius < 1e-32) {
        sum.message = "the trust region collapsed";
        break;
      }
    }
  }
  if (sum.message.empty()) sum.message = "iteration limit";
  sum.final_cost = cost;
  return sum;
}

}  // namespace panopose
