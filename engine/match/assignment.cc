#include "engine/match/assignment.h"

#include <algorithm>
#include <cmath>

namespace panopose {

std::vector<int> SolveAssignment(const CostMatrix& cost, double reject_cost) {
  const int r = cost.rows, c = cost.cols;
  std::vector<int> result(r, -1);
  if (r == 0 || c == 0) return result;
  // Square (r + c) problem: real pairs top-left, "row unpaired" top-right diagonal,
  // "column unpaired" bottom-left diagonal, dummy-dummy bottom-right (free).
  const int n = r + c;
  const double half = 0.5 * reject_cost;
  // Anything at least reject_cost is never better than leaving both unpaired, so
  // forbidden cells only need to be clearly worse than that.
  const double big = std::max(1.0, std::fabs(reject_cost)) * 4.0 * (n + 1) + 1e6;
  std::vector<double> a(size_t(n) * n, 0.0);
  auto at = [&](int i, int j) -> double& { return a[size_t(i) * n + j]; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double v;
      if (i < r && j < c) {
        const double x = cost(i, j);
        v = (std::isfinite(x) && x < reject_cost) ? x : big;
      } else if (i < r) {
        v = (j - c == i) ? half : big;
      } else if (j < c) {
        v = (i - r == j) ? half : big;
      } else {
        v = 0.0;
      }
      at(i, j) = v;
    }
  // e-maxx Hungarian, 1-based potentials.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0), minv(n + 1);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  std::vector<char> used(n + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = at(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  for (int j = 1; j <= c; ++j) {
    const int i = p[j] - 1;
    if (i >= 0 && i < r) {
      const double x = cost(i, j - 1);
      if (std::isfinite(x) && x < reject_cost) result[i] = j - 1;
    }
  }
  return result;
}

std::vector<int> InvertAssignment(const std::vector<int>& row_to_col, int cols) {
  std::vector<int> inv(cols, -1);
  for (size_t i = 0; i < row_to_col.size(); ++i)
    if (row_to_col[i] >= 0) inv[row_to_col[i]] = static_cast<int>(i);
  return inv;
}

}  // namespace panopose
