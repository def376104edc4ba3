#include "stride/wbc/plan_reference.hpp"

#include <algorithm>
#include <cmath>

#include "stride/math/rotation.hpp"

namespace stride::wbc {

namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

constexpr double kNsToS = 1e-9;

}  // namespace

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kEmpty:
      return "empty plan";
    case PlanStatus::kExpired:
      return "plan expired";
    case PlanStatus::kFlight:
      return "flight phase";
  }
  return "unknown";
}

bool toContactState(msg::ContactMode mode, ContactState& out) {
  switch (mode) {
    case msg::ContactMode::CONTACT_DOUBLE_SUPPORT:
      out = ContactState::kDoubleSupport;
      return true;
    case msg::ContactMode::CONTACT_RIGHT_STANCE:
      out = ContactState::kRightStance;
      return true;
    case msg::ContactMode::CONTACT_LEFT_STANCE:
      out = ContactState::kLeftStance;
      return true;
    case msg::ContactMode::CONTACT_FLIGHT:
      return false;
  }
  return false;
}

std::int64_t planHorizonEnd(const msg::LocomotionPlan& plan) {
  return plan.horizon_start_ns +
         static_cast<std::int64_t>(std::llround(plan.knot_count * plan.knot_dt * 1e9));
}

PlanStatus PlanTracker::evaluate(const msg::LocomotionPlan& plan, std::int64_t t_ns,
                                 const TscWorkspace& ws, double swing_height, TscReference& ref) {
  const int n = static_cast<int>(std::min<std::uint32_t>(plan.knot_count, 32));
  if (n == 0 || !(plan.knot_dt > 0.0)) return PlanStatus::kEmpty;
  if (t_ns > planHorizonEnd(plan)) return PlanStatus::kExpired;

  // knot interval [k, k+1] containing t and the fraction α inside it
  const double s = std::max(0.0, (t_ns - plan.horizon_start_ns) * kNsToS / plan.knot_dt);
  const int k = std::clamp(static_cast<int>(std::floor(s)), 0, std::max(0, n - 2));
  const int k1 = std::min(k + 1, n - 1);
  const double alpha = k1 == k ? 0.0 : std::clamp(s - k, 0.0, 1.0);
  const msg::SrbKnot& a = plan.knots[static_cast<std::size_t>(k)];
  const msg::SrbKnot& b = plan.knots[static_cast<std::size_t>(k1)];
  const msg::SrbKnot& now =
      plan.knots[static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(s)), 0, n - 1))];

  ContactState contact{};
  if (!toContactState(now.contact_mode, contact)) return PlanStatus::kFlight;

  auto lerp = [alpha](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return ((1.0 - alpha) * x + alpha * y).eval();
  };
  TscReference out;
  out.contact = contact;
  out.com_position = lerp(vec(a.com_position), vec(b.com_position));
  out.com_velocity = lerp(vec(a.com_velocity), vec(b.com_velocity));
  out.com_acceleration = k1 == k
                             ? Eigen::Vector3d::Zero()
                             : ((vec(b.com_velocity) - vec(a.com_velocity)) / plan.knot_dt).eval();
  // yaw is unwrapped towards knot a before blending
  Eigen::Vector3d rpy_b = vec(b.rpy);
  rpy_b.z() = math::unwrapNear(rpy_b.z(), a.rpy[2]);
  const Eigen::Vector3d rpy = lerp(vec(a.rpy), rpy_b);
  const Eigen::Vector3d rpy_rate = lerp(vec(a.rpy_rate), vec(b.rpy_rate));
  const Eigen::Matrix3d E = math::rpyRateToWorldOmega(rpy);
  out.torso_rotation = math::rpyToRotation(rpy);
  out.torso_omega = E * rpy_rate;
  out.torso_omega_dot = k1 == k ? Eigen::Vector3d::Zero()
                                : (E * (vec(b.rpy_rate) - vec(a.rpy_rate)) / plan.knot_dt).eval();

  // the planned single-rigid-body wrench goes to the stance foot; in double support it is split
  Vector6d u;
  u.head<3>() = lerp(vec(a.force), vec(b.force));
  u.tail<3>() = lerp(vec(a.moment), vec(b.moment));
  for (int f = 0; f < 2; ++f) {
    out.foot_wrench[f] =
        inStance(contact, f) ? (u / numStanceFeet(contact)).eval() : Vector6d::Zero();
  }

  // swing foot
  const int sw = swingFoot(contact);
  if (sw < 0) {
    swing_foot_ = -1;
  } else {
    const double t = t_ns * kNsToS;
    if (sw != swing_foot_) {
      // a new swing starts where the foot is now
      swing_foot_ = sw;
      const model::Placement& X = ws.X_WF[sw];
      swing_.liftoff_position = X.translation;
      swing_.liftoff_yaw = std::atan2(X.rotation(1, 0), X.rotation(0, 0));
      swing_.liftoff_time = t;
      swing_.touchdown_position = swing_.liftoff_position;
      swing_.touchdown_yaw = swing_.liftoff_yaw;
      swing_.touchdown_time = plan.stance_end_ns * kNsToS;
    }
    // the target follows the plan's latest foothold for this foot (δc adapts it every solve)
    for (std::uint32_t i = 0; i < std::min<std::uint32_t>(plan.next_footstep_count, 2); ++i) {
      const msg::Footstep& step = plan.next_footsteps[i];
      if (static_cast<int>(step.foot) != sw) continue;
      swing_.touchdown_position = vec(step.position);
      swing_.touchdown_yaw = step.yaw;
      swing_.touchdown_time = step.touchdown_time_ns * kNsToS;
      break;
    }
    swing_.height = swing_height;
    out.swing = swing_.evaluate(t);
  }
  ref = out;
  return PlanStatus::kOk;
}

}  // namespace stride::wbc
