// The previous MPC answer moved onto the stages of the next QP, as a warm start for the interior
// point (issue #18 §1). The MPC re-plans every 1/rate_hz = T_s/2, so knot k of the next QP sits
// half a knot after knot k of the previous one; at a touchdown the schedule also loses its first
// footstep, so footstep j + 1 of the previous answer is footstep j of the next. Reusing the
// previous answer unshifted (the solver's own warm start) keeps both of those offsets, which is
// why it was slow on the ticks after a touchdown (docs/mpc.md, docs/qp.md).
#pragma once

#include <Eigen/Core>

#include "stride/mpc/mpc.hpp"
#include "stride/qp/types.hpp"

namespace stride::mpc {

/// Sizes `out` for the layout (allocates; call once, outside the loop).
void resizeWarmPoint(const QpLayout& layout, WarmPoint& out);

/// Writes into `out` the answer `previous` moved forward by `shift_stages` = Δt / T_s ≥ 0 knots:
/// every stage-indexed block (u_k, x_k, the dynamics, m_x, CWC and leg-extension rows) is the
/// previous one interpolated at k + shift_stages, held at the horizon's end. With `touchdown`,
/// the footstep blocks (δc_j, the step-size and crossing rows) move down by one, the last one
/// repeated. No allocation when `out` was sized by resizeWarmPoint.
void shiftPreviousSolution(const QpLayout& layout, const qp::QpResult& previous,
                           double shift_stages, bool touchdown, WarmPoint& out);

}  // namespace stride::mpc
