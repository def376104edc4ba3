// Swing-foot reference between lift-off and touchdown (feeds the swing task of eq.
// (PD_task_command)).
//
// Horizontal motion and the straight-line height change follow the minimum-jerk profile
// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵; the clearance is added as h · 64 τ³ (1 − τ)³, which peaks at h at
// mid-swing. Both have zero velocity and acceleration at lift-off and touchdown.
#pragma once

#include <Eigen/Core>

namespace stride::wbc {

struct SwingSample {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      // p^d in W
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      // ṗ^d
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  // p̈^d
  double yaw{0.0};                                        // foot heading ψ^d
  double yaw_rate{0.0};
};

struct SwingTrajectory {
  Eigen::Vector3d liftoff_position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d touchdown_position{Eigen::Vector3d::Zero()};
  double liftoff_yaw{0.0};
  double touchdown_yaw{0.0};
  double liftoff_time{0.0};  // s of sim time
  double touchdown_time{0.0};
  double height{0.08};  // clearance h

  /// The reference at sim time t, clamped to [liftoff_time, touchdown_time].
  [[nodiscard]] SwingSample evaluate(double t) const;
};

}  // namespace stride::wbc
