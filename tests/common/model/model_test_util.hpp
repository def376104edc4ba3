// Helpers shared by the model tests: the real robot, seeded random states, finite differences.
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "stride/model/model.hpp"

namespace stride::model::test {

/// stride's URDF from the source tree (not $STRIDE_MODEL: tests check the file we ship).
inline const RobotModel& humanoid() {
  static const RobotModel model =
      loadRobotModel(std::string(STRIDE_SOURCE_DIR) + "/common/model/robots/mit_humanoid.urdf");
  return model;
}

/// Seeded random states (Drake-style: never an unseeded Eigen::Random).
class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  Eigen::VectorXd configuration(const RobotModel& model) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < 3; ++i) q[i] = uniform(-1.0, 1.0);
    Eigen::Vector4d quat;
    for (int i = 0; i < 4; ++i) quat[i] = uniform(-1.0, 1.0);
    q.segment<4>(3) = quat.normalized();
    for (int j = 0; j < model.numJoints(); ++j) {
      const double lo = std::max(model.jointLowerLimits()[j], -1.5);
      const double hi = std::min(model.jointUpperLimits()[j], 1.5);
      q[7 + j] = uniform(lo, hi);
    }
    return q;
  }

  Eigen::VectorXd vector(int n, double scale) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = uniform(-scale, scale);
    return v;
  }

 private:
  std::mt19937 rng_;
};

/// q ⊕ (v t)
inline Eigen::VectorXd advance(const RobotModel& model, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& v, double t) {
  Eigen::VectorXd out(model.nq());
  integrate(model, q, v * t, out);
  return out;
}

/// Rotation vector of R (log map).
inline Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// The posture of the reference notes: base at z = 0.7, hip pitch −0.4, knee 0.9, ankle −0.45.
inline Eigen::VectorXd referencePosture(const RobotModel& model, double hip, double knee,
                                        double ankle) {
  Eigen::VectorXd q = model.neutralConfiguration();
  q[2] = 0.7;
  for (const std::string side : {"right", "left"}) {
    q[7 + model.jointIndex(side + "_hip_pitch")] = hip;
    q[7 + model.jointIndex(side + "_knee")] = knee;
    q[7 + model.jointIndex(side + "_ankle")] = ankle;
  }
  return q;
}

}  // namespace stride::model::test
