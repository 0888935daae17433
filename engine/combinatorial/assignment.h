#pragma once
// Maximum-weight assignment (a permutation of n rows to n columns), the
// matching step of object swapping (paper §4.3).

#include <vector>

namespace ipack::engine {

/// The column of each row in an assignment of largest total weight.
/// weight[r][c] of a forbidden pair is -infinity (or NaN); the diagonal must
/// be allowed, so that the identity is a feasible answer. Weights are
/// compared to 1e-9 of the largest magnitude (they are rounded to integers
/// for the min-cost flow); among equal totals the result is deterministic.
/// @param weight square, n x n
/// @return assignment[r] = column of row r; empty if weight is not square
std::vector<int> max_weight_assignment(const std::vector<std::vector<double>>& weight);

}  // namespace ipack::engine
