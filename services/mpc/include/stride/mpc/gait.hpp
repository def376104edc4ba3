// The fixed-timing, single-support gait schedule (the paper's Sec. III-C): stances of T_st
// alternate between the feet; a touchdown ends each stance.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "stride/mpc/types.hpp"

namespace stride::mpc {

/// Where the gait is now: which foot stands, since when, and how it is oriented.
struct GaitPhase {
  int stance_foot{kRightFoot};
  double stance_start{0.0};  // s, sim time of the touchdown that began this stance
  double stance_yaw{0.0};    // heading of the stance foot in W, rad
};

/// One scheduled touchdown inside the horizon, mapped to the stage whose η_k = 1.
struct ScheduledTouchdown {
  int foot{kRightFoot};  // the foot that lands
  double time{0.0};      // s
  int stage{-1};         // k with η_k = 1 (round((time − t_0)/T_s)), -1 when outside the horizon
};

/// The touchdowns after `now` (first, second) and their stages in a horizon of N steps of T_s.
/// A touchdown maps to the stage boundary nearest to it (at least stage 1); it is in the horizon
/// when its stage is in [1, N − 1] (the step then shows in x_{k+1}).
struct TouchdownSchedule {
  std::array<ScheduledTouchdown, kMaxFootsteps> touchdowns{};
  int count{0};  // touchdowns inside the horizon (1 or 2 with the paper's N T_s > T_st)
};

[[nodiscard]] inline TouchdownSchedule scheduleTouchdowns(const GaitPhase& gait, double now,
                                                          double T_st, double T_s, int N) {
  TouchdownSchedule s;
  // the end of the current stance; an overdue touchdown (the caller has not switched the stance
  // yet) is treated as imminent
  double t_next = gait.stance_start + T_st;
  if (t_next < now) t_next = now;
  int foot = otherFoot(gait.stance_foot);
  for (int j = 0; j < kMaxFootsteps; ++j) {
    ScheduledTouchdown& td = s.touchdowns[static_cast<std::size_t>(j)];
    td.foot = foot;
    td.time = t_next + j * T_st;
    // nearest stage boundary, ties up, and never stage 0: u_0 always belongs to the foot that
    // stands now, so the held wrench is never one planned for a foot still in the air
    const int stage = std::max(1, static_cast<int>(std::floor((td.time - now) / T_s + 0.5 + 1e-9)));
    td.stage = stage <= N - 1 ? stage : -1;
    if (td.stage >= 0) ++s.count;
    foot = otherFoot(foot);
  }
  return s;
}

}  // namespace stride::mpc
