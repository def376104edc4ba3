#include "stride/wbc/swing_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "stride/math/rotation.hpp"

namespace stride::wbc {

void Quintic::plan(double t_start, double x0, double v0, double a0, double t_end, double x1,
                   double v1) {
  t0 = t_start;
  t1 = std::max(t_end, t_start + 1e-6);
  const double T = t1 - t0, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  // x(s) = c0 + c1 s + c2 s² + c3 s³ + c4 s⁴ + c5 s⁵ with x(0), ẋ(0), ẍ(0) = x0, v0, a0 and
  // x(T), ẋ(T), ẍ(T) = x1, v1, 0 (the classical closed form)
  c[0] = x0;
  c[1] = v0;
  c[2] = 0.5 * a0;
  const double h = x1 - x0 - v0 * T - 0.5 * a0 * T2;
  const double dv = v1 - v0 - a0 * T;
  const double da = -a0;
  c[3] = (10.0 * h - 4.0 * dv * T + 0.5 * da * T2) / T3;
  c[4] = (-15.0 * h + 7.0 * dv * T - da * T2) / T4;
  c[5] = (6.0 * h - 3.0 * dv * T + 0.5 * da * T2) / T5;
}

void Quintic::evaluate(double t, double& x, double& v, double& a) const {
  if (t >= t1) {
    const double s = t1 - t0;
    x = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
    v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
    a = 0.0;
    // beyond the end the coordinate continues at its final velocity (zero for every use but none)
    x += v * (t - t1);
    return;
  }
  const double s = std::max(0.0, t - t0);
  x = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
  v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
  a = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]));
}

double SwingTrajectory::landingPitch(const Eigen::Vector3d& normal, double yaw) {
  // the foot's x axis along the plane: R_y(θ) x = (cos θ, 0, −sin θ) in the yaw frame must be
  // orthogonal to n, so tan θ = n_x'/n_z with n_x' the normal's component along the heading
  const Eigen::Vector3d n = normal.z() > 0.1 ? normal.normalized() : Eigen::Vector3d::UnitZ();
  const double n_forward = n.x() * std::cos(yaw) + n.y() * std::sin(yaw);
  return std::atan2(n_forward, n.z());
}

void SwingTrajectory::start(double t, const Eigen::Vector3d& position, double yaw, double pitch,
                            const SwingTarget& target, const SwingShape& shape,
                            double terrain_peak) {
  active_ = true;
  shape_ = shape;
  target_ = target;
  target_.yaw = math::unwrapNear(target.yaw, yaw);
  t_liftoff_ = t;
  p_liftoff_ = position;
  pitch_liftoff_ = pitch;
  t_apex_ = t + 0.5 * std::max(0.0, target.time - t);
  SwingSample now;
  now.position = position;
  now.yaw = yaw;
  z_apex_ = -1e9;
  planFrom(t, now, terrain_peak);
}

void SwingTrajectory::planFrom(double t, const SwingSample& now, double terrain_peak) {
  const double t_td = std::max(target_.time, t + 1e-3);
  for (int i = 0; i < 2; ++i)
    xy_[static_cast<std::size_t>(i)].plan(t, now.position(i), now.velocity(i), now.acceleration(i),
                                          t_td, target_.position(i), 0.0);
  yaw_.plan(t, now.yaw, now.yaw_rate, now.yaw_acceleration, t_td, target_.yaw, 0.0);
  pitch_landing_ = landingPitch(target_.normal, target_.yaw);
  // the apex height never decreases during a swing (a re-plan must not pull the foot down early)
  const double apex =
      std::max({p_liftoff_.z(), target_.position.z(), terrain_peak}) + shape_.height;
  z_apex_ = std::max(z_apex_, apex);
  if (t < t_apex_) {
    z_up_.plan(t, now.position.z(), now.velocity.z(), now.acceleration.z(), t_apex_, z_apex_, 0.0);
    z_down_.plan(t_apex_, z_apex_, 0.0, 0.0, t_td, target_.position.z(), -shape_.touchdown_speed);
  } else {
    z_down_.plan(t, now.position.z(), now.velocity.z(), now.acceleration.z(), t_td,
                 target_.position.z(), -shape_.touchdown_speed);
  }
}

bool SwingTrajectory::retarget(double t, const SwingTarget& target, double terrain_peak) {
  if (!active_) return false;
  if (t > target_.time - shape_.min_replan_time) return false;  // too late to move the foot
  SwingTarget next = target;
  next.yaw = math::unwrapNear(target.yaw, target_.yaw);
  const bool moved =
      (next.position - target_.position).norm() > 1e-6 || std::abs(next.yaw - target_.yaw) > 1e-6 ||
      std::abs(next.time - target_.time) > 1e-6 || (next.normal - target_.normal).norm() > 1e-6 ||
      terrain_peak + shape_.height > z_apex_ + 1e-6;
  if (!moved) return false;
  const SwingSample now = evaluate(t);
  // the apex time follows the new touchdown time, but never moves into the past
  const double t_apex = t_liftoff_ + 0.5 * std::max(0.0, next.time - t_liftoff_);
  if (t < t_apex_) t_apex_ = std::max(t_apex, t + 1e-3);
  target_ = next;
  planFrom(t, now, terrain_peak);
  return true;
}

SwingSample SwingTrajectory::evaluate(double t) const {
  SwingSample out;
  if (!active_) return out;
  for (int i = 0; i < 2; ++i)
    xy_[static_cast<std::size_t>(i)].evaluate(t, out.position(i), out.velocity(i),
                                              out.acceleration(i));
  yaw_.evaluate(t, out.yaw, out.yaw_rate, out.yaw_acceleration);
  double z = 0.0, vz = 0.0, az = 0.0;
  if (t < t_apex_ && t < z_up_.t1) {
    z_up_.evaluate(t, z, vz, az);
  } else {
    z_down_.evaluate(t, z, vz, az);
  }
  const double t_td = z_down_.t1;
  if (t > t_td) {
    // late: keep descending, the speed ramped from v_0 = touchdown_speed to v_d = descent_speed
    // with a smoothstep σ over the ramp: v = v_0 + (v_d − v_0) σ(s/r)
    const double s = t - t_td, r = std::max(shape_.descent_ramp, 1e-6);
    const double v0 = shape_.touchdown_speed, dv = shape_.descent_speed - v0;
    if (s < r) {
      const double u = s / r;
      const double sigma = u * u * (3 - 2 * u);
      const double sigma_int = r * (u * u * u - 0.5 * u * u * u * u);  // ∫σ ds
      z = target_.position.z() - v0 * s - dv * sigma_int;
      vz = -(v0 + dv * sigma);
      az = -dv * (6 * u - 6 * u * u) / r;
    } else {
      z = target_.position.z() - v0 * s - dv * (0.5 * r + (s - r));
      vz = -shape_.descent_speed;
      az = 0.0;
    }
  }
  out.position.z() = z;
  out.velocity.z() = vz;
  out.acceleration.z() = az;
  // pitch: held, then a smoothstep to the landing pitch over the last pitch_blend of the swing
  const double duration = std::max(t_td - t_liftoff_, 1e-6);
  const double blend_start = t_liftoff_ + (1.0 - shape_.pitch_blend) * duration;
  if (t <= blend_start || shape_.pitch_blend <= 0.0) {
    out.pitch = pitch_liftoff_;
  } else if (t >= t_td) {
    out.pitch = pitch_landing_;
  } else {
    const double w = shape_.pitch_blend * duration;
    const double u = (t - blend_start) / w;
    const double sigma = u * u * (3 - 2 * u);
    out.pitch = pitch_liftoff_ + sigma * (pitch_landing_ - pitch_liftoff_);
    out.pitch_rate = (pitch_landing_ - pitch_liftoff_) * (6 * u - 6 * u * u) / w;
  }
  return out;
}

}  // namespace stride::wbc
