// Optimal rectangular assignment (Hungarian / Kuhn-Munkres, O(n^3)) with a reject
// cost: a pair is only made when its cost is below `reject_cost`, and the total
// cost of pairs plus reject_cost/2 per unpaired row and column is minimal.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace panopose {

constexpr double kForbidden = std::numeric_limits<double>::infinity();

struct CostMatrix {
  int rows = 0, cols = 0;
  std::vector<double> data;  // row-major; kForbidden (or any non-finite) = never pair
  CostMatrix() = default;
  CostMatrix(int r, int c, double fill = kForbidden) : rows(r), cols(c), data(size_t(r) * c, fill) {}
  double& operator()(int r, int c) { return data[size_t(r) * cols + c]; }
  double operator()(int r, int c) const { return data[size_t(r) * cols + c]; }
};

// For each row the column it is paired with, or -1.
std::vector<int> SolveAssignment(const CostMatrix& cost, double reject_cost);

// The inverse map: for each column its row, or -1.
std::vector<int> InvertAssignment(const std::vector<int>& row_to_col, int cols);

}  // namespace panopose
