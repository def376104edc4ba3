#include "stride/wbc/swing_trajectory.hpp"

#include <algorithm>

#include "stride/math/rotation.hpp"

namespace stride::wbc {

SwingSample SwingTrajectory::evaluate(double t) const {
  SwingSample out;
  const double duration = touchdown_time - liftoff_time;
  if (duration <= 0.0) {
    out.position = touchdown_position;
    out.yaw = touchdown_yaw;
    return out;
  }
  const double tau = std::clamp((t - liftoff_time) / duration, 0.0, 1.0);
  const double inv = 1.0 / duration;
  // minimum-jerk blend s(τ) and its τ-derivatives
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  const double s = 10 * t3 - 15 * t4 + 6 * t5;
  const double ds = (30 * t2 - 60 * t3 + 30 * t4) * inv;
  const double dds = (60 * tau - 180 * t2 + 120 * t3) * inv * inv;
  // clearance bump b(τ) = 64 τ³ (1 − τ)³
  const double u = 1.0 - tau;
  const double b = 64 * t3 * u * u * u;
  const double db = 64 * (3 * t2 * u * u * u - 3 * t3 * u * u) * inv;
  const double ddb = 64 * (6 * tau * u * u * u - 18 * t2 * u * u + 6 * t3 * u) * inv * inv;

  const Eigen::Vector3d delta = touchdown_position - liftoff_position;
  out.position = liftoff_position + s * delta;
  out.velocity = ds * delta;
  out.acceleration = dds * delta;
  out.position.z() += height * b;
  out.velocity.z() += height * db;
  out.acceleration.z() += height * ddb;
  const double dyaw = math::wrapAngle(touchdown_yaw - liftoff_yaw);
  out.yaw = liftoff_yaw + s * dyaw;
  out.yaw_rate = ds * dyaw;
  return out;
}

}  // namespace stride::wbc
