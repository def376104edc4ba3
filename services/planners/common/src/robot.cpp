#include "stride/planners/robot.hpp"

#include <Eigen/Geometry>

#include "stride/math/rotation.hpp"

namespace stride::planners {

LipModel lipModelFromRobot(const model::RobotModel& robot) {
  model::RobotData data(robot);
  const Eigen::VectorXd& q = robot.nominalConfiguration();
  LipModel m;
  m.mass = robot.totalMass();
  m.gravity = -robot.gravity().z();
  const Vec3 com = model::centerOfMass(robot, data, q);
  model::updateFramePlacements(robot, data);
  const double sole_z =
      data.frame_placements[static_cast<std::size_t>(robot.footFrame(model::Foot::kRight))]
          .translation.z();
  m.z0 = com.z() - sole_z;
  m.l_t = robot.lToe(model::Foot::kRight);
  m.l_h = robot.lHeel(model::Foot::kRight);
  return m;
}

LipObserver::LipObserver(const model::RobotModel& r)
    : robot(r), data(r), q(Eigen::VectorXd::Zero(r.nq())), v(Eigen::VectorXd::Zero(r.nv())) {}

LipState observeLipState(LipObserver& o, const msg::RobotState& s, const GaitClock& gait,
                         double yaw_hint) {
  for (int i = 0; i < 3; ++i) {
    o.q(i) = s.base_position[static_cast<std::size_t>(i)];
    o.v(i) = s.base_linear_velocity[static_cast<std::size_t>(i)];
    o.v(3 + i) = s.base_angular_velocity[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < 4; ++i) o.q(3 + i) = s.base_orientation[static_cast<std::size_t>(i)];
  const int nj = std::min<int>(o.robot.numJoints(), static_cast<int>(s.joint_position.size()));
  for (int j = 0; j < nj; ++j) {
    o.q(7 + j) = s.joint_position[static_cast<std::size_t>(j)];
    o.v(6 + j) = s.joint_velocity[static_cast<std::size_t>(j)];
  }
  LipState x;
  x.time = static_cast<double>(s.header.sim_time_ns) * 1e-9;
  x.com = model::centerOfMass(o.robot, o.data, o.q);
  x.com_velocity = model::comJacobian(o.robot, o.data, o.q) * o.v;
  const Eigen::Quaterniond quat(o.q(3), o.q(4), o.q(5), o.q(6));
  const Eigen::Matrix3d R_WB = quat.normalized().toRotationMatrix();
  x.heading = math::unwrapNear(math::rotationToRpy(R_WB).z(), yaw_hint);
  const model::Placement& sole = model::framePlacement(
      o.robot, o.data, o.robot.footFrame(static_cast<model::Foot>(gait.stance_foot)));
  x.stance_foot = gait.stance_foot;
  x.stance_start = gait.stance_start;
  x.stance_position = sole.translation;
  x.stance_yaw = math::unwrapNear(std::atan2(sole.rotation(1, 0), sole.rotation(0, 0)), x.heading);
  return x;
}

}  // namespace stride::planners
