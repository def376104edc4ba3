#include "stride/wbc/settings.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace stride::wbc {

TscSettings TscSettings::paperDefaults() {
  TscSettings s;
  // Table II.
  s.K_P_t << 100, 100, 100, 10, 10, 20;
  s.K_D_t << 30, 30, 50, 50, 50, 50;
  s.K_P_sw << 350, 350, 560, 70, 70;
  s.K_D_sw << 10, 10, 17, 7, 7;
  // bent-knee stance: hip pitch −0.4, knee 0.9, ankle −0.45 rad; arms hanging.
  s.q_nominal.setZero();
  for (int leg = 0; leg < 2; ++leg) {
    s.q_nominal(5 * leg + 2) = -0.4;
    s.q_nominal(5 * leg + 3) = 0.9;
    s.q_nominal(5 * leg + 4) = -0.45;
  }
  return s;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TscSettings readTscSettings(const app::ConfigFile& file) {
  TscSettings s = TscSettings::paperDefaults();
  const app::ConfigNode r = file.root();
  const app::Bounds gain = app::Bounds::closed(0.0, 1e6);
  r.read("K_P_t", s.K_P_t, gain);
  r.read("K_D_t", s.K_D_t, gain);
  r.read("K_P_sw", s.K_P_sw, gain);
  r.read("K_D_sw", s.K_D_sw, gain);
  r.read("K_P_q", s.K_P_q, gain);
  r.read("K_D_q", s.K_D_q, gain);
  r.read("K_D_CM", s.K_D_CM, gain);
  r.read("Q_t", s.Q_t, gain);
  r.read("Q_sw", s.Q_sw, gain);
  r.read("Q_q", s.Q_q, gain);
  r.read("Q_qdd", s.Q_qdd, app::Bounds::closed(1e-12, 1e6));  // keeps the Hessian PD in q̈
  r.read("Q_CM", s.Q_CM, gain);
  r.read("R_tau", s.R_tau, app::Bounds::closed(1e-14, 1e6));
  r.read("R_u", s.R_u, app::Bounds::closed(1e-12, 1e6));
  r.read("qdd_max", s.qdd_max, app::Bounds::closed(1e-3, 1e6));
  const app::ConfigNode contact = r.child("contact");
  contact.read("mu", s.contact.mu, app::Bounds::closed(1e-3, 10.0));
  contact.read("F_z_max", s.contact.F_z_max, app::Bounds::closed(1e-3, 1e6));
  contact.read("roll_free", s.contact.roll_free);
  const app::ConfigNode swing = r.child("swing");
  swing.read("height", s.swing.height, app::Bounds::closed(0.0, 1.0));
  swing.read("pitch_blend", s.swing.pitch_blend, app::Bounds::closed(0.0, 1.0));
  swing.read("min_replan_time", s.swing.min_replan_time, app::Bounds::closed(0.0, 1.0));
  swing.read("touchdown_speed", s.swing.touchdown_speed, app::Bounds::closed(0.0, 2.0));
  r.child("weight_shift").read("fraction", s.weight_shift.fraction, app::Bounds::closed(0.0, 1.0));
  const app::ConfigNode obs = r.child("external_wrench_observer");
  obs.read("enabled", s.wrench_observer.enabled);
  obs.read("time_constant", s.wrench_observer.time_constant, app::Bounds::closed(1e-3, 10.0));
  obs.read("gate_after_touchdown", s.wrench_observer.gate_after_touchdown,
           app::Bounds::closed(0.0, 1.0));
  obs.read("max_force", s.wrench_observer.max_force, app::Bounds::nonNegative());
  obs.read("max_torque", s.wrench_observer.max_torque, app::Bounds::nonNegative());
  r.readEnum("plan_feedforward", s.plan_feedforward,
             {{"planned_states", TscSettings::PlanFeedforward::kPlannedStates},
              {"contact_wrench", TscSettings::PlanFeedforward::kContactWrench}});
  const app::ConfigNode fb = r.child("fallback_stepper");
  fb.read("steps", s.fallback_stepper.steps, 0, 100);
  fb.read("step_width", s.fallback_stepper.step_width, app::Bounds::closed(0.05, 0.6));
  fb.read("max_step_length", s.fallback_stepper.max_step_length, app::Bounds::closed(0.0, 1.0));
  fb.read("max_step_width", s.fallback_stepper.max_step_width, app::Bounds::closed(0.05, 1.0));
  const app::ConfigNode safety = r.child("safety");
  safety.read("state_stale_s", s.safety.state_stale_s, app::Bounds::closed(1e-4, 60.0));
  safety.read("damping_kd", s.safety.damping_kd, app::Bounds::closed(0.0, 1e4));
  safety.read("plan_stale_s", s.safety.plan_stale_s, app::Bounds::closed(1e-3, 60.0));
  safety.read("qp_dump_dir", s.safety.qp_dump_dir);
  safety.read("max_qp_dumps", s.safety.max_qp_dumps, 0, 1000000);
  if (r.has("q_nominal")) {
    r.read("q_nominal", s.q_nominal, app::Bounds{-kInf, kInf});
    s.q_nominal_from_model = false;
  }
  r.read("arm_swing_gain", s.arm_swing_gain, app::Bounds::closed(-10.0, 10.0));
  r.read("standing_com_height", s.standing_com_height, app::Bounds{-kInf, 5.0});
  const app::ConfigNode qp = r.child("qp");
  qp.readEnum("solver", s.qp_solver,
              {{"active_set", TscSettings::QpSolver::kActiveSet},
               {"interior_point", TscSettings::QpSolver::kInteriorPoint}});
  qp.read("max_iterations", s.qp_max_iterations, 1, 1000000);
  qp.read("tolerance", s.qp_tolerance, app::Bounds::closed(1e-14, 1.0));
  file.finish();
  return s;
}

}  // namespace

TscSettings parseTscSettings(const std::string& yaml_text, const std::string& origin) {
  return readTscSettings(app::ConfigFile::fromString(yaml_text, origin));
}

TscSettings loadTscSettings(const std::string& path) {
  return readTscSettings(app::ConfigFile(path));
}

}  // namespace stride::wbc
