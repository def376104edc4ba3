#include "stride/perception/terrain_planes.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace stride::perception {

const char* toString(PlaneStatus status) {
  switch (status) {
    case PlaneStatus::kOk:
      return "ok";
    case PlaneStatus::kStale:
      return "stale";
    case PlaneStatus::kMissing:
      return "missing";
    case PlaneStatus::kTooFar:
      return "too_far";
    case PlaneStatus::kPoorFit:
      return "poor_fit";
  }
  return "?";
}

const char* toString(StepPlaneSource source) {
  switch (source) {
    case StepPlaneSource::kLanding:
      return "landing";
    case StepPlaneSource::kStance:
      return "stance";
    case StepPlaneSource::kKinematics:
      return "kinematics";
  }
  return "?";
}

PlaneChoice selectPlane(const interface::TerrainEstimate& estimate, std::uint32_t foot,
                        msg::TerrainRegionRole role, const Eigen::Vector3d& foothold,
                        std::int64_t now_ns, const PlaneSelectionSettings& s) {
  PlaneChoice choice;
  // the nearest plane of this foot and role (a plan may carry two landings of one foot)
  int best = -1;
  double best_d = 0.0;
  for (int k = 0; k < estimate.plane_count && k < interface::kMaxTerrainPlanes; ++k) {
    const Plane& p = estimate.planes[static_cast<std::size_t>(k)];
    if (p.foot != foot || p.role != role) continue;
    const double d = (p.center.head<2>() - foothold.head<2>()).norm();
    if (best < 0 || d < best_d) {
      best = k;
      best_d = d;
    }
  }
  if (best < 0) return choice;
  choice.plane = estimate.planes[static_cast<std::size_t>(best)];
  choice.age_s = static_cast<double>(now_ns - estimate.t) * 1e-9;
  const Plane& p = choice.plane;
  const bool ground_truth = p.fit_model == msg::TerrainFitModel::TERRAIN_FIT_GROUND_TRUTH;
  if (choice.age_s > s.max_age_s || choice.age_s < -s.max_age_s) {
    choice.status = PlaneStatus::kStale;
  } else if (best_d > s.max_center_distance) {
    choice.status = PlaneStatus::kTooFar;
  } else if (!ground_truth && (p.support_count < static_cast<std::uint32_t>(s.min_support) ||
                               p.fit_rms > s.max_fit_rms || p.normal_std > s.max_normal_std)) {
    choice.status = PlaneStatus::kPoorFit;
  } else if (!p.usable() || !(p.normal.z() > std::cos(s.max_tilt))) {
    choice.status = PlaneStatus::kPoorFit;
  } else {
    choice.status = PlaneStatus::kOk;
  }
  return choice;
}

Plane planeUnderSole(const Eigen::Matrix3d& R_WF, const Eigen::Vector3d& p_WF, bool level) {
  Eigen::Vector3d n = level ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(R_WF.col(2));
  if (!(n.z() > 0.1)) n = Eigen::Vector3d::UnitZ();  // a foot on its side is no ground
  Plane p;
  p.normal = n.normalized();
  p.offset = p.normal.dot(p_WF);
  p.center = p_WF;
  return p;
}

StepPlane chooseStepPlane(const interface::TerrainEstimate& estimate, std::uint32_t stance_foot,
                          std::uint32_t swing_foot, const Eigen::Vector3d& foothold,
                          const Eigen::Vector3d& stance_sole, std::int64_t now_ns,
                          const PlaneSelectionSettings& settings, const Plane& fallback) {
  StepPlane out;
  const PlaneChoice landing =
      selectPlane(estimate, swing_foot, msg::TerrainRegionRole::TERRAIN_REGION_LANDING, foothold,
                  now_ns, settings);
  const PlaneChoice stance =
      selectPlane(estimate, stance_foot, msg::TerrainRegionRole::TERRAIN_REGION_STANCE, stance_sole,
                  now_ns, settings);
  out.landing_status = landing.status;
  out.stance_status = stance.status;
  if (landing.status == PlaneStatus::kOk) {
    out.plane = landing.plane;
    out.source = StepPlaneSource::kLanding;
    out.age_s = landing.age_s;
  } else if (stance.status == PlaneStatus::kOk) {
    out.plane = stance.plane;
    out.source = StepPlaneSource::kStance;
    out.age_s = stance.age_s;
  } else {
    out.plane = fallback;
    out.source = StepPlaneSource::kKinematics;
    out.age_s = estimate.t > 0 ? static_cast<double>(now_ns - estimate.t) * 1e-9 : 0.0;
  }
  return out;
}

Eigen::Matrix3d terrainAlignedFrame(const Eigen::Vector3d& normal, double yaw) {
  // x: the tangent of the plane that points along the heading seen from above,
  // (cos ψ, sin ψ, s) with s such that x · n = 0 (n_z > 0 always admits one)
  const Eigen::Vector3d z = normal.normalized();
  const double c = std::cos(yaw), sn = std::sin(yaw);
  Eigen::Vector3d x(c, sn, -(z.x() * c + z.y() * sn) / z.z());
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace stride::perception
