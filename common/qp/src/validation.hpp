// Allocation-free input checks used inside solve() (validate() in types.hpp adds the convexity
// check, which allocates).
#pragma once

#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// Sizes, finite values, NaN-free bounds, l ≤ u, x_lower ≤ x_upper; for dense P also symmetry.
ValidationReport checkShapesAndValues(const DenseQpProblem& problem);
ValidationReport checkShapesAndValues(const SparseQpProblem& problem);

}  // namespace stride::qp::detail
