// What a consumer of TerrainEstimate (the MPC, the swing planner) needs: the plane of one foot and
// role with a staleness test, the fallback plane under a stance foot from kinematics, and the
// terrain-aligned foot frame {F} of the paper's eq. (13). The estimate is the interface's neutral
// form (stride/interface/terrain.hpp, interface::readTerrainEstimate converts the message).
//
//   interface::TerrainEstimate est;  interface::readTerrainEstimate(msg, est);
//   StepPlane p = chooseStepPlane(est, stance_foot, swing_foot, foothold_W, stance_sole_W, now_ns,
//                                 sel, planeUnderSole(R_WF, p_WF, true));
//   // p.plane: A_P, b_P for eq. (terrain_plane); p.source says which one (and if it is a fallback)
//   Eigen::Matrix3d R_WF = terrainAlignedFrame(p.plane.normal, yaw);   // cone frame of eq. (13)
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "stride/interface/terrain.hpp"

namespace stride::perception {

/// A plane A_P p = b_P with the unit normal A_P (z > 0), and what perception said about it.
using Plane = interface::TerrainPlane;

struct PlaneSelectionSettings {
  double max_age_s{0.3};             // older estimates (now − scan time, sim) are stale
  double max_center_distance{0.08};  // m: the region must be centred this close to the foothold
  int min_support{6};                // inliers
  double max_fit_rms{0.015};         // m
  double max_normal_std{0.15};       // rad
  double max_tilt{0.7};              // rad from vertical (a plane steeper than this is not ground)
};

enum class PlaneStatus : std::uint8_t {
  kOk,       // fresh, near, well supported
  kStale,    // the estimate is older than max_age_s (or from the future: a restarted plant)
  kMissing,  // no plane for this foot and role in the estimate (or no estimate)
  kTooFar,   // the region is centred farther than max_center_distance from the foothold
  kPoorFit   // too few inliers, too large an RMS or normal uncertainty, or too steep
};
const char* toString(PlaneStatus status);

struct PlaneChoice {
  PlaneStatus status{PlaneStatus::kMissing};
  Plane plane{};      // the plane examined (meaningful unless kMissing)
  double age_s{0.0};  // now − scan time
};

/// The plane of `foot` with `role` in the estimate (the one centred nearest `foothold`, W, where
/// the consumer needs it); its age is tested against now_ns (sim time of the consumer's
/// observation). A plane that is not usable() (not a unit normal with z > 0.1) is kPoorFit.
PlaneChoice selectPlane(const interface::TerrainEstimate& estimate, std::uint32_t foot,
                        msg::TerrainRegionRole role, const Eigen::Vector3d& foothold,
                        std::int64_t now_ns, const PlaneSelectionSettings& settings);

/// The plane through a sole frame from kinematics: its z axis as the normal when !level (the
/// ground the foot stands on, if it stands flat on it), else level at the sole's height.
Plane planeUnderSole(const Eigen::Matrix3d& R_WF, const Eigen::Vector3d& p_WF, bool level);

enum class StepPlaneSource : std::uint8_t {
  kLanding,    // the landing region of the swing foot (what eq. (terrain_plane) wants)
  kStance,     // the region under the stance foot (the paper's tangent plane of the contact)
  kKinematics  // fallback: the plane given by the caller (e.g. planeUnderSole at touchdown)
};
const char* toString(StepPlaneSource source);

struct StepPlane {
  Plane plane{};
  StepPlaneSource source{StepPlaneSource::kKinematics};
  PlaneStatus landing_status{PlaneStatus::kMissing};  // why the landing plane was (not) taken
  PlaneStatus stance_status{PlaneStatus::kMissing};
  double age_s{0.0};
  bool degraded() const { return source == StepPlaneSource::kKinematics; }
};

/// The plane for the next foothold of `swing_foot` (landing region when usable, else the stance
/// region of `stance_foot` when usable, else `fallback`).
StepPlane chooseStepPlane(const interface::TerrainEstimate& estimate, std::uint32_t stance_foot,
                          std::uint32_t swing_foot, const Eigen::Vector3d& foothold,
                          const Eigen::Vector3d& stance_sole, std::int64_t now_ns,
                          const PlaneSelectionSettings& settings, const Plane& fallback);

/// R_WF of a foot frame aligned with the terrain: z = normal (z > 0), x = the tangent of the plane
/// that points along the heading yaw seen from above, y = z × x (the paper's {F} of eq. (13) on
/// sloped ground; on level ground the yaw frame).
Eigen::Matrix3d terrainAlignedFrame(const Eigen::Vector3d& normal, double yaw);

}  // namespace stride::perception
