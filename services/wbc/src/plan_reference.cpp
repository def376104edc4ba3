#include "stride/wbc/plan_reference.hpp"

#include <algorithm>
#include <cmath>

#include "stride/math/rotation.hpp"

namespace stride::wbc {

namespace ifc = stride::interface;

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kEmpty:
      return "empty plan";
    case PlanStatus::kExpired:
      return "plan expired";
  }
  return "unknown";
}

void footPitchYaw(const Eigen::Matrix3d& R, double& pitch, double& yaw) {
  const Eigen::Vector3d rpy = math::rotationToRpy(R);
  pitch = rpy.y();
  yaw = rpy.z();
}

void PlanTracker::reset() {
  swing_foot_ = -1;
  swing_.stop();
}

PlanStatus PlanTracker::evaluate(const ifc::Plan& plan, const ifc::GaitState& gait, ifc::TimeNs t,
                                 const TscWorkspace& ws, const SwingShape& shape,
                                 TscReference& ref) {
  const int n = std::min(plan.knot_count, ifc::kMaxKnots);
  if (n == 0 || !(plan.knot_dt > 0.0)) return PlanStatus::kEmpty;
  if (t > plan.horizonEnd()) return PlanStatus::kExpired;

  // knot interval [k, k+1] containing t and the fraction α inside it
  const double s = std::max(0.0, ifc::toSeconds(t - plan.horizon_start) / plan.knot_dt);
  const int k = std::clamp(static_cast<int>(std::floor(s)), 0, std::max(0, n - 2));
  const int k1 = std::min(k + 1, n - 1);
  const double alpha = k1 == k ? 0.0 : std::clamp(s - k, 0.0, 1.0);
  const ifc::PlanKnot& a = plan.knots[static_cast<std::size_t>(k)];
  const ifc::PlanKnot& b = plan.knots[static_cast<std::size_t>(k1)];
  auto lerp = [alpha](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return ((1.0 - alpha) * x + alpha * y).eval();
  };

  const int stance = gait.stance_foot;
  const int sw = 1 - stance;
  TscReference out;
  out.contact = stance == 0 ? ContactState::kRightStance : ContactState::kLeftStance;
  out.com_position = lerp(a.com_position, b.com_position);
  out.com_velocity = lerp(a.com_velocity, b.com_velocity);
  out.com_acceleration =
      k1 == k ? Eigen::Vector3d::Zero() : ((b.com_velocity - a.com_velocity) / plan.knot_dt).eval();
  // yaw is unwrapped towards knot a before blending
  Eigen::Vector3d rpy_b = b.rpy;
  rpy_b.z() = math::unwrapNear(rpy_b.z(), a.rpy.z());
  const Eigen::Vector3d rpy = lerp(a.rpy, rpy_b);
  const Eigen::Matrix3d E = math::rpyRateToWorldOmega(rpy);
  out.torso_rotation = math::rpyToRotation(rpy);
  out.torso_omega = E * lerp(a.rpy_rate, b.rpy_rate);
  out.torso_omega_dot =
      k1 == k ? Eigen::Vector3d::Zero() : (E * (b.rpy_rate - a.rpy_rate) / plan.knot_dt).eval();

  // the planned wrench, held per knot, for the foot that is actually in stance
  const int ku = plan.knotAt(t, stance);
  for (auto& u : out.foot_wrench) u.setZero();
  if (ku >= 0) {
    const ifc::PlanKnot& h = plan.knots[static_cast<std::size_t>(ku)];
    out.foot_wrench[static_cast<std::size_t>(stance)].head<3>() = h.force;
    out.foot_wrench[static_cast<std::size_t>(stance)].tail<3>() = h.moment;
  }

  // the swing: started at the stance's beginning, aimed at the plan's foothold for that foot
  const double t_s = ifc::toSeconds(t);
  const ifc::Footstep* step = plan.footstepFor(sw);
  SwingTarget target;
  const model::Placement& X = ws.X_WF[static_cast<std::size_t>(sw)];
  if (step) {
    target.position = step->position;
    target.yaw = step->yaw;
    target.normal = step->normal;
  } else {
    // no foothold for this foot in the plan: step in place
    target.position =
        swing_.active() && swing_foot_ == sw ? swing_.target().position : X.translation;
    double pitch = 0.0, yaw = 0.0;
    footPitchYaw(X.rotation, pitch, yaw);
    target.yaw = swing_.active() && swing_foot_ == sw ? swing_.target().yaw : yaw;
  }
  target.time = ifc::toSeconds(gait.planned_touchdown);
  if (sw != swing_foot_ || gait.stance_start != swing_stance_start_ || !swing_.active()) {
    // a new swing starts where the foot is now
    double pitch = 0.0, yaw = 0.0;
    footPitchYaw(X.rotation, pitch, yaw);
    swing_.start(ifc::toSeconds(gait.stance_start) > t_s ? t_s : ifc::toSeconds(gait.stance_start),
                 X.translation, yaw, pitch, target, shape);
    swing_foot_ = sw;
    swing_stance_start_ = gait.stance_start;
  } else {
    (void)swing_.retarget(t_s, target);
  }
  out.swing = swing_.evaluate(t_s);
  ref = out;
  return PlanStatus::kOk;
}

}  // namespace stride::wbc
