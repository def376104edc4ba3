// Allocation-free input checks used inside solve() (validate() in types.hpp adds the convexity
// check, which allocates).
#pragma once

#include <Eigen/Core>

#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// Sizes, finite values, NaN-free bounds, l ≤ u, x_lower ≤ x_upper; for dense P also symmetry.
ValidationReport checkShapesAndValues(const DenseQpProblem& problem);
ValidationReport checkShapesAndValues(const SparseQpProblem& problem);

/// P ⪰ 0 for a dense P, without allocating: P + εI (ε = 1e-9·max(1, max|P|)) is positive definite,
/// i.e. its Cholesky factorization in `workspace` (at least n × n) succeeds, iff P has no
/// eigenvalue below −ε. The failure names the column at which the factorization stops.
ValidationReport checkPositiveSemidefinite(const Eigen::MatrixXd& P, Eigen::MatrixXd& workspace);

}  // namespace stride::qp::detail
