// A deterministic sweep of perturbed controller ticks, shared by the TSC test that compares the
// active set with the interior point and by the benchmark that times them (BM_TscQpSweep): joints
// ±0.15 rad around the nominal posture, velocities up to ±1, CoM and torso references off by up to
// 5 cm / 0.2 rad, swing-foot targets up to 10 cm away, the three contact states in turn.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "stride/wbc/tsc.hpp"

namespace stride::wbc::testing {

struct PerturbedTick {
  Eigen::VectorXd q, v;
  TscReference ref;
};

/// `count` ticks from a fixed seed; ws is used to build each standing reference.
inline std::vector<PerturbedTick> perturbedTicks(const TaskSpaceController& tsc, TscWorkspace& ws,
                                                 const model::RobotModel& model, int count) {
  std::vector<PerturbedTick> ticks;
  ticks.reserve(static_cast<std::size_t>(count));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < count; ++trial) {
    PerturbedTick t;
    t.q = model.nominalConfiguration();
    for (int j = 7; j < t.q.size(); ++j) t.q(j) += 0.15 * unit(rng);
    t.v = Eigen::VectorXd::Zero(model.nv());
    for (int j = 0; j < t.v.size(); ++j) t.v(j) = unit(rng);
    (void)tsc.updateState(t.q, t.v, ws);
    const double com_height =
        ws.data.com.z() - 0.5 * (ws.X_WF[0].translation.z() + ws.X_WF[1].translation.z());
    t.ref = tsc.standingReference(ws, com_height);
    t.ref.contact = static_cast<ContactState>(trial % 3);
    t.ref.com_position += 0.05 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    t.ref.torso_rotation =
        Eigen::AngleAxisd(0.2 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1.0).normalized())
            .toRotationMatrix();
    const int sw = swingFoot(t.ref.contact);
    if (sw >= 0) {
      t.ref.foot_wrench[1 - sw] = t.ref.foot_wrench[0] + t.ref.foot_wrench[1];
      t.ref.swing.position =
          ws.X_WF[sw].translation + 0.1 * Eigen::Vector3d(unit(rng), unit(rng), 1.0 + unit(rng));
      t.ref.swing.velocity = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    }
    ticks.push_back(t);
  }
  return ticks;
}

}  // namespace stride::wbc::testing
