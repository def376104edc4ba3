// The KKT residuals of a primal-dual point (definitions in types.hpp), from products the caller
// has already formed, so that a solver can report them without allocating.
#pragma once

#include <Eigen/Core>

#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// Fills objective, residuals and their relative forms of r (r.x, r.z_ineq, r.z_bound are read);
/// stationarity (size n) is a workspace that holds Px + q + Aᵀy + Gᵀz + z_bound on return.
void fillKktResiduals(const Eigen::VectorXd& q, const Eigen::VectorXd& b, const Eigen::VectorXd& l,
                      const Eigen::VectorXd& u, const Eigen::VectorXd& x_lower,
                      const Eigen::VectorXd& x_upper, const Eigen::VectorXd& Px,
                      const Eigen::VectorXd& Ax, const Eigen::VectorXd& Gx,
                      const Eigen::VectorXd& Aty, const Eigen::VectorXd& Gtz,
                      Eigen::VectorXd& stationarity, QpResult& r);

}  // namespace stride::qp::detail
