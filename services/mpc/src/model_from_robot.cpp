#include "stride/math/rotation.hpp"
#include "stride/model/algorithms.hpp"
#include "stride/model/robot_data.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/mpc/srb_model.hpp"

namespace stride::mpc {

MpcModel makeMpcModel(const stride::model::RobotModel& robot) {
  stride::model::RobotData data(robot);
  const Eigen::VectorXd& q = robot.nominalConfiguration();
  MpcModel m;
  m.mass = robot.totalMass();
  m.gravity = -robot.gravity().z();
  const Mat3 I_W = stride::model::compositeInertiaAboutCom(robot, data, q);
  const Eigen::Quaterniond q_WB(q[3], q[4], q[5], q[6]);
  const Mat3 R_WB = q_WB.normalized().toRotationMatrix();
  m.inertia_B = R_WB.transpose() * I_W * R_WB;
  m.inertia_B = 0.5 * (m.inertia_B + m.inertia_B.transpose()).eval();
  const Vec3 com = stride::model::centerOfMass(robot, data, q);
  stride::model::updateFramePlacements(robot, data);
  const double sole_z =
      data.frame_placements[static_cast<std::size_t>(robot.footFrame(stride::model::Foot::kRight))]
          .translation.z();
  m.com_height = com.z() - sole_z;
  m.l_t = robot.lToe(stride::model::Foot::kRight);
  m.l_h = robot.lHeel(stride::model::Foot::kRight);
  return m;
}

}  // namespace stride::mpc
