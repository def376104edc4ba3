// The matrix-vector products the interior point asks of a problem (P x, A x, Aᵀy, G x, Gᵀz), the
// same for the dense and the sparse problem types; a backend derives from this and binds its
// problem.
#pragma once

#include <Eigen/Core>

namespace stride::qp::detail {

template <class ProblemType>
class ProblemProducts {
 public:
  using Problem = ProblemType;
  using VecRef = Eigen::Ref<Eigen::VectorXd>;
  using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;

  void multiplyP(ConstVecRef x, VecRef out) const { out.noalias() = p_->P * x; }
  void multiplyA(ConstVecRef x, VecRef out) const {
    if (out.size()) out.noalias() = p_->A * x;
  }
  void multiplyAt(ConstVecRef y, VecRef out) const {
    if (y.size())
      out.noalias() = p_->A.transpose() * y;
    else
      out.setZero();
  }
  void multiplyG(ConstVecRef x, VecRef out) const {
    if (out.size()) out.noalias() = p_->G * x;
  }
  void multiplyGt(ConstVecRef z, VecRef out) const {
    if (z.size())
      out.noalias() = p_->G.transpose() * z;
    else
      out.setZero();
  }

 protected:
  const Problem* p_{};  // the problem being solved, bound by the backend
};

}  // namespace stride::qp::detail
