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

LipState observeLipState(LipObserver& o, const interface::MeasuredState& s, int stance_foot,
                         double yaw_hint) {
  o.q = s.q;
  o.v = s.v;
  LipState x;
  x.time = interface::toSeconds(s.t);
  x.com = model::centerOfMass(o.robot, o.data, o.q);
  x.com_velocity = model::comJacobian(o.robot, o.data, o.q) * o.v;
  const Eigen::Matrix3d R_WB = model::layout::baseQuaternion(o.q).normalized().toRotationMatrix();
  x.heading = math::unwrapNear(math::rotationToRpy(R_WB).z(), yaw_hint);
  const model::Placement& sole = model::framePlacement(
      o.robot, o.data, o.robot.footFrame(static_cast<model::Foot>(stance_foot)));
  x.stance_foot = stance_foot;
  x.stance_position = sole.translation;
  x.stance_yaw = math::unwrapNear(std::atan2(sole.rotation(1, 0), sole.rotation(0, 0)), x.heading);
  return x;
}

}  // namespace stride::planners
