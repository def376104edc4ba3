// What a consumer of TerrainEstimate (the MPC, the swing planner) needs, in neutral types: the
// plane of one foot and role with a staleness test, the fallback plane under a stance foot from
// kinematics, and the terrain-aligned foot frame {F} of the paper's eq. (13).
//
//   TerrainSnapshot snap = readTerrainEstimate(msg);        // perception/messages.hpp (the node)
//   StepPlane p = chooseStepPlane(snap, stance_foot, swing_foot, foothold_W, now_ns, sel,
//                                 planeUnderSole(R_WF, p_WF, true));
//   // p.plane: A_P, b_P for eq. (terrain_plane); p.source says which one (and if it is a fallback)
//   Eigen::Matrix3d R_WF = terrainAlignedFrame(p.plane.normal, yaw);   // cone frame of eq. (13)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "stride/perception/surface_fit.hpp"
#include "stride/perception/terrain_estimator.hpp"

namespace stride::perception {

/// A plane A_P p = b_P with the unit normal A_P (z > 0).
struct Plane {
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  double offset{0.0};
  /// z of the plane above (x, y).
  double heightAt(double x, double y) const {
    return (offset - normal.x() * x - normal.y() * y) / normal.z();
  }
};

/// One TerrainPlane of an estimate, in neutral form.
struct PlaneEntry {
  Region region{};
  Plane plane{};
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};  // foothold on the plane
  double radius{0.0};
  double fit_rms{0.0};
  int support{0};
  int outliers{0};
  double normal_std{0.0};
  bool ground_truth{false};
  FitModel model{FitModel::kPlane};
  std::int64_t oldest_ns{0}, newest_ns{0};
};

/// One TerrainEstimate in neutral form.
struct TerrainSnapshot {
  bool valid{false};              // false: never received (or rejected)
  std::int64_t scan_time_ns{0};   // sim time of the newest scan in it (its header.sim_time_ns)
  std::int64_t state_time_ns{0};  // sim time of the RobotState that placed its regions
  bool ground_truth{false};
  int count{0};
  std::array<PlaneEntry, kMaxRegions> planes{};
};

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
  PlaneEntry entry{};  // the entry examined (meaningful unless kMissing)
  double age_s{0.0};   // now − scan time
};

/// The plane of `foot` with `role` in the snapshot; the test of its age is against now_ns (sim
/// time of the consumer's observation). `foothold` (W) is where the consumer needs the plane.
PlaneChoice selectPlane(const TerrainSnapshot& snapshot, int foot, RegionRole role,
                        const Eigen::Vector3d& foothold, std::int64_t now_ns,
                        const PlaneSelectionSettings& settings);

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
StepPlane chooseStepPlane(const TerrainSnapshot& snapshot, int stance_foot, int swing_foot,
                          const Eigen::Vector3d& foothold, const Eigen::Vector3d& stance_sole,
                          std::int64_t now_ns, const PlaneSelectionSettings& settings,
                          const Plane& fallback);

/// R_WF of a foot frame aligned with the terrain: z = normal (z > 0), x = the tangent of the plane
/// that points along the heading yaw seen from above, y = z × x (the paper's {F} of eq. (13) on
/// sloped ground; on level ground the yaw frame).
Eigen::Matrix3d terrainAlignedFrame(const Eigen::Vector3d& normal, double yaw);

}  // namespace stride::perception
