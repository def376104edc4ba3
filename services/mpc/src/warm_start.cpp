#include "stride/mpc/warm_start.hpp"

#include <algorithm>
#include <cmath>

namespace stride::mpc {
namespace {

// out block k = previous block at k + s, linear between neighbours, clamped to [first, last]
void shiftBlocks(const Eigen::VectorXd& from, Eigen::VectorXd& to, int first, int last, double s,
                 int block, auto offset) {
  const int whole = static_cast<int>(std::floor(s));
  const double f = s - whole;
  for (int k = first; k <= last; ++k) {
    const int a = std::min(k + whole, last);
    const int b = std::min(k + whole + 1, last);
    to.segment(offset(k), block) =
        (1.0 - f) * from.segment(offset(a), block) + f * from.segment(offset(b), block);
  }
}

}  // namespace

void resizeWarmPoint(const QpLayout& layout, WarmPoint& out) {
  out.x.setZero(layout.numVariables());
  out.y_eq.setZero(layout.numEqualities());
  out.z_ineq.setZero(layout.numInequalities());
}

void shiftPreviousSolution(const QpLayout& L, const qp::QpResult& previous, double shift_stages,
                           bool touchdown, WarmPoint& out) {
  const int N = L.N;
  const double s = std::max(0.0, shift_stages);
  constexpr int kCone = math::kLineFootConeRows;
  constexpr int kStepRows = 4;  // step size x, y, z and the crossing guard of one footstep
  // variables: u_0..u_{N−1}, x_1..x_N, then δc_j
  shiftBlocks(previous.x, out.x, 0, N - 1, s, kNu, [&](int k) { return L.u(k); });
  shiftBlocks(previous.x, out.x, 1, N, s, kNx, [&](int k) { return L.x(k); });
  for (int j = 0; j < kMaxFootsteps; ++j) {
    const int from = touchdown ? std::min(j + 1, kMaxFootsteps - 1) : j;
    out.x.segment<3>(L.dc(j)) = previous.x.segment<3>(L.dc(from));
  }
  // equalities: N dynamics blocks of kNx rows, N rows m_x = 0, then the two plane rows
  shiftBlocks(previous.y_eq, out.y_eq, 0, N - 1, s, kNx, [](int k) { return k * kNx; });
  shiftBlocks(previous.y_eq, out.y_eq, 0, N - 1, s, 1, [&](int k) { return N * kNx + k; });
  out.y_eq.tail<2>() = previous.y_eq.tail<2>();
  // inequalities: N CWC blocks, kMaxFootsteps step blocks, then the leg rows of k = 1..N_le
  shiftBlocks(previous.z_ineq, out.z_ineq, 0, N - 1, s, kCone, [](int k) { return k * kCone; });
  const int step_rows = N * kCone;
  for (int j = 0; j < kMaxFootsteps; ++j) {
    const int from = touchdown ? std::min(j + 1, kMaxFootsteps - 1) : j;
    out.z_ineq.segment<kStepRows>(step_rows + kStepRows * j) =
        previous.z_ineq.segment<kStepRows>(step_rows + kStepRows * from);
  }
  if (L.N_le > 0) {
    const int leg_rows = step_rows + kStepRows * kMaxFootsteps;
    shiftBlocks(previous.z_ineq, out.z_ineq, 1, L.N_le, s, 2,
                [&](int k) { return leg_rows + 2 * (k - 1); });
  }
}

}  // namespace stride::mpc
