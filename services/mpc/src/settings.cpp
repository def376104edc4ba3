#include "stride/mpc/settings.hpp"

#include <cmath>
#include <sstream>

#include "stride/app/config.hpp"

namespace stride::mpc {

MpcSettings loadMpcSettings(const std::filesystem::path& path) {
  const std::string file = path.string();
  const app::ConfigFile config(file);
  const app::ConfigNode r = config.root();
  MpcSettings s;
  r.read("T_s", s.T_s);
  r.read("N", s.N, 2, kMaxHorizon);
  r.read("N_le", s.N_le, 0, kMaxHorizon);
  r.read("Q_p", s.Q_p);
  r.read("gamma_p", s.gamma_p);
  r.read("Q_v", s.Q_v);
  r.read("gamma_v", s.gamma_v);
  r.read("Q_Theta", s.Q_Theta);
  r.read("gamma_Theta", s.gamma_Theta);
  r.read("Q_Theta_dot", s.Q_Theta_dot);
  r.read("gamma_Theta_dot", s.gamma_Theta_dot);
  r.read("R_F", s.R_F);
  r.read("gamma_F", s.gamma_F);
  r.read("R_m", s.R_m);
  r.read("gamma_m", s.gamma_m);
  r.read("R_c", s.R_c);
  r.read("dc_max", s.dc_max);
  r.read("dc_max_z", s.dc_max_z);
  r.read("r_max", s.r_max);
  r.read("M_b", s.M_b);
  r.read("w_min", s.w_min);
  r.read("mu", s.mu);
  r.read("F_z_max", s.F_z_max);
  r.read("h_c", s.h_c);
  r.read("step_width", s.step_width);
  r.readEnum(
      "foothold_reference", s.foothold_reference,
      {{"capture_point", FootholdReference::kCapturePoint}, {"hlip", FootholdReference::kHlip}});
  r.readEnum(
      "terrain_source", s.terrain_source,
      {{"stance_plane", TerrainSource::kStancePlane}, {"estimate", TerrainSource::kEstimate}});
  r.readEnum("discretization", s.discretization,
             {{"forward_euler", Discretization::kForwardEuler},
              {"zero_order_hold", Discretization::kZeroOrderHold}});
  r.read("disturbance_gain", s.disturbance_gain);
  r.read("use_external_wrench_estimate", s.use_external_wrench_estimate);
  r.readEnum("qp_solver", s.qp_solver,
             {{"riccati", QpSolverKind::kRiccati}, {"sparse_ldl", QpSolverKind::kSparseLdl}});
  r.read("qp_max_iterations", s.qp_max_iterations, 1, 100000);
  r.read("qp_tolerance", s.qp_tolerance);
  r.read("warm_start", s.warm_start);
  r.read("failure_dump_dir", s.failure_dump_dir);
  r.read("max_failure_dumps", s.max_failure_dumps, 0, 1000000);
  r.read("rate_hz", s.rate_hz);
  r.read("input_timeout_s", s.input_timeout_s);
  r.read("terrain_timeout_s", s.terrain_timeout_s);
  r.read("delay_compensation_s", s.delay_compensation_s);
  config.finish();
  validateMpcSettings(s, file);
  return s;
}

void validateMpcSettings(const MpcSettings& s, const std::string& source) {
  const auto require = [&](bool ok, const std::string& key, double value, const std::string& why) {
    if (!ok) {
      std::ostringstream os;
      os << source << ": " << key << " = '" << value << "': " << why;
      throw MpcConfigError(os.str());
    }
  };
  require(s.T_s > 0.0, "T_s", s.T_s, "must be > 0");
  require(s.N >= 2 && s.N <= kMaxHorizon, "N", s.N, "must be in [2, 31]");
  require(s.N_le >= 0 && s.N_le < s.N, "N_le", s.N_le, "must be in [0, N)");
  require(s.T_st > s.T_s, "T_st", s.T_st, "must exceed T_s");
  for (const auto& [key, gamma] :
       {std::pair{"gamma_p", s.gamma_p}, std::pair{"gamma_v", s.gamma_v},
        std::pair{"gamma_Theta", s.gamma_Theta}, std::pair{"gamma_Theta_dot", s.gamma_Theta_dot},
        std::pair{"gamma_F", s.gamma_F}, std::pair{"gamma_m", s.gamma_m}}) {
    require(gamma > 0.0 && gamma <= 1.0, key, gamma, "a decay rate must be in (0, 1]");
  }
  for (const auto& [key, w] :
       {std::pair{"Q_p", s.Q_p}, std::pair{"Q_v", s.Q_v}, std::pair{"Q_Theta", s.Q_Theta},
        std::pair{"Q_Theta_dot", s.Q_Theta_dot}, std::pair{"R_F", s.R_F}, std::pair{"R_m", s.R_m},
        std::pair{"R_c", s.R_c}}) {
    require(w.minCoeff() >= 0.0, key, w.minCoeff(), "weights must be >= 0");
  }
  require(s.R_F.minCoeff() > 0.0, "R_F", s.R_F.minCoeff(), "force weights must be > 0");
  require(s.R_m.minCoeff() > 0.0, "R_m", s.R_m.minCoeff(), "moment weights must be > 0");
  require(s.dc_max.minCoeff() > 0.0, "dc_max", s.dc_max.minCoeff(), "must be > 0");
  require(s.dc_max_z > 0.0, "dc_max_z", s.dc_max_z, "must be > 0");
  require(s.r_max.minCoeff() > 0.0, "r_max", s.r_max.minCoeff(), "must be > 0");
  require(s.M_b > 0.0, "M_b", s.M_b, "must be > 0");
  require(s.w_min >= 0.0 && s.w_min < s.dc_max.y(), "w_min", s.w_min, "must be in [0, dc_max[1])");
  require(s.mu > 0.0, "mu", s.mu, "must be > 0");
  require(s.F_z_max > 0.0, "F_z_max", s.F_z_max, "must be > 0");
  require(s.h_c >= 0.0, "h_c", s.h_c, "must be >= 0 (0: the model's nominal height)");
  require(s.step_width >= 0.0, "step_width", s.step_width, "must be >= 0");
  require(s.disturbance_gain >= 0.0 && s.disturbance_gain <= 1.0, "disturbance_gain",
          s.disturbance_gain, "must be in [0, 1]");
  require(s.qp_max_iterations > 0, "qp_max_iterations", s.qp_max_iterations, "must be > 0");
  require(s.qp_tolerance > 0.0, "qp_tolerance", s.qp_tolerance, "must be > 0");
  require(s.rate_hz > 0.0 && s.rate_hz <= 1000.0, "rate_hz", s.rate_hz, "must be in (0, 1000]");
  require(s.input_timeout_s > 0.0, "input_timeout_s", s.input_timeout_s, "must be > 0");
  require(s.terrain_timeout_s > 0.0, "terrain_timeout_s", s.terrain_timeout_s, "must be > 0");
  require(s.delay_compensation_s >= 0.0 && s.delay_compensation_s <= 0.5, "delay_compensation_s",
          s.delay_compensation_s, "must be in [0, 0.5] s");
  require(s.max_failure_dumps >= 0, "max_failure_dumps", s.max_failure_dumps, "must be >= 0");
}

}  // namespace stride::mpc
