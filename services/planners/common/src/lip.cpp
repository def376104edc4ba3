#include "stride/planners/lip.hpp"

#include <algorithm>

namespace stride::planners {

Vec3 LipPlan::copAt(double t) const {
  if (knot_count <= 0) return stance_position;
  if (knot_count == 1 || !(knot_dt > 0.0)) return knots[0].cop;
  const double s = std::max(0.0, (t - start_time) / knot_dt);
  const int k = std::clamp(static_cast<int>(std::floor(s)), 0, knot_count - 2);
  const LipKnot& a = knots[static_cast<std::size_t>(k)];
  const LipKnot& b = knots[static_cast<std::size_t>(k + 1)];
  if (a.stance_foot != b.stance_foot) return a.cop;
  const double alpha = std::clamp(s - k, 0.0, 1.0);
  return (1.0 - alpha) * a.cop + alpha * b.cop;
}

}  // namespace stride::planners
