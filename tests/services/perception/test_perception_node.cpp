// The perception node (no bus): real plant messages in, TerrainEstimate and ServiceHealth out.
// Regions from the feet, from a plan and from the nominal step; the modes and their recovery;
// a restarted plant; bad input; the ground-truth mode; the message round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "node_fixture.hpp"
#include "stride/perception/messages.hpp"
#include "stride/perception/terrain_planes.hpp"

namespace {

using namespace stride;
using namespace stride::perception;
using namespace stride::perception::testing;

constexpr std::int64_t kMs = 1'000'000;

double normalErrorDeg(const msg::TerrainPlane& p, const plant::Terrain& t) {
  const Eigen::Vector3d n(p.normal[0], p.normal[1], p.normal[2]);
  return std::acos(std::clamp(n.dot(t.normal(p.center[0], p.center[1])), -1.0, 1.0)) * 180.0 / M_PI;
}

const msg::TerrainPlane* findPlane(const msg::TerrainEstimate& e, int foot,
                                   msg::TerrainRegionRole role) {
  for (std::uint32_t k = 0; k < e.plane_count; ++k)
    if (static_cast<int>(e.planes[k].foot) == foot && e.planes[k].role == role) return &e.planes[k];
  return nullptr;
}

TEST(PerceptionNode, StandingInATroughGivesStanceAndNominalLandingPlanes) {
  StandingPlant stand(wave22(), 1.2);  // base over the trough at x0 + λ
  PerceptionNode node(robotModel(), PerceptionSettings{});
  std::int64_t now = 0;
  const msg::TerrainEstimate* e = nullptr;
  for (int k = 0; k < 25; ++k) {  // 1 s of sim time
    stand.next();
    now += 40 * kMs;
    node.onRobotState(stand.state(), now);
    e = node.onHeightScan(stand.scan(), now);
    ASSERT_NE(e, nullptr);
    ASSERT_TRUE(msg::isFinite(*e)) << msg::nonFiniteField(*e);
  }
  EXPECT_EQ(node.mode(), NodeMode::kOk) << node.reason();
  EXPECT_EQ(e->header.sim_time_ns, stand.scan().header.sim_time_ns);
  EXPECT_EQ(e->scan_seq, stand.scan().header.seq);
  EXPECT_EQ(e->state_sim_time_ns, stand.state().header.sim_time_ns);
  EXPECT_EQ(e->scans_fused, 25u);
  EXPECT_FALSE(e->ground_truth);
  EXPECT_EQ(std::string(e->header.source_id.view()), "perception");
  ASSERT_EQ(e->plane_count, 4u);
  const auto kStance = msg::TerrainRegionRole::TERRAIN_REGION_STANCE;
  const auto kLanding = msg::TerrainRegionRole::TERRAIN_REGION_LANDING;
  for (int foot = 0; foot < 2; ++foot) {
    const msg::TerrainPlane* s = findPlane(*e, foot, kStance);
    const msg::TerrainPlane* l = findPlane(*e, foot, kLanding);
    ASSERT_TRUE(s && l) << "foot " << foot;
    // the stance region is centred on the sole; the landing one ahead of the other sole
    const Eigen::Vector3d sole = node.solePosition(foot), other = node.solePosition(1 - foot);
    EXPECT_NEAR(s->center[0], sole.x(), 1e-9);
    EXPECT_NEAR(s->center[1], sole.y(), 1e-9);
    EXPECT_EQ(s->center_source, msg::TerrainRegionSource::TERRAIN_SOURCE_KINEMATICS);
    EXPECT_NEAR(l->center[0], other.x() + 0.15, 0.01);
    EXPECT_NEAR(l->center[1], other.y() + (foot == 1 ? 0.2 : -0.2), 0.01);
    EXPECT_EQ(l->center_source, msg::TerrainRegionSource::TERRAIN_SOURCE_NOMINAL_STEP);
    // against the analytic terrain (measured: stance ~0.3° / 0.3 mm, landing on the flank ~1°)
    for (const msg::TerrainPlane* p : {s, l}) {
      EXPECT_EQ(p->fit_model, msg::TerrainFitModel::TERRAIN_FIT_QUADRATIC);
      EXPECT_LT(normalErrorDeg(*p, stand.terrain()), 3.0)
          << "foot " << foot << " role " << static_cast<int>(p->role);
      EXPECT_NEAR(p->center[2], stand.terrain().height(p->center[0], p->center[1]), 0.005);
      EXPECT_GT(p->support_count, 12u);
      EXPECT_LT(p->fit_rms, 0.006);
      EXPECT_GT(p->normal_std, 0.0);
      EXPECT_LE(p->oldest_sample_ns, p->newest_sample_ns);
      EXPECT_LE(p->newest_sample_ns, e->header.sim_time_ns);
      EXPECT_NEAR(std::hypot(std::hypot(p->normal[0], p->normal[1]), p->normal[2]), 1.0, 1e-12);
    }
    // the landing region lies on the flank of the next ridge: clearly sloped
    EXPECT_GT(std::acos(l->normal[2]) * 180.0 / M_PI, 10.0);
  }
  // the grid: known cells around the feet and ahead, unknown elsewhere (and zero there)
  int known = 0;
  for (std::size_t k = 0; k < e->grid_known.size(); ++k) {
    if (e->grid_known[k]) {
      ++known;
    } else {
      EXPECT_EQ(e->grid_height[k], 0.0F);
    }
  }
  EXPECT_EQ(e->grid_rows, 32u);
  EXPECT_NEAR(e->grid_resolution, 0.08, 1e-12);
  EXPECT_GT(known, 40);
  EXPECT_LT(known, 400);
  const msg::ServiceHealth h = node.health();
  EXPECT_EQ(h.mode, msg::HealthMode::HEALTH_OK);
  EXPECT_EQ(h.messages_in, 50u);
  EXPECT_EQ(h.messages_out, 25u);
  EXPECT_EQ(h.solver_failures, 0u);
  EXPECT_EQ(h.fallbacks, 25u);  // every estimate used the nominal step (no plan)
  EXPECT_GT(h.loop_time_us, 0.0);
}

msg::LocomotionPlan planFor(const msg::RobotState& state, msg::ContactMode mode, int next_foot,
                            Eigen::Vector2d next_xy) {
  msg::LocomotionPlan p{};
  p.header.sim_time_ns = state.header.sim_time_ns;
  p.contact_mode = mode;
  p.next_footstep_count = 1;
  p.next_footsteps[0].foot = static_cast<std::uint32_t>(next_foot);
  p.next_footsteps[0].position = {next_xy.x(), next_xy.y(), 0.0};
  return p;
}

TEST(PerceptionNode, AFreshPlanPlacesTheLandingRegionAndAStaleOneDoesNot) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  stand.next();
  node.onRobotState(stand.state(), 0);
  const Eigen::Vector2d foothold(1.42, 0.11);
  node.onPlan(planFor(stand.state(), msg::ContactMode::CONTACT_RIGHT_STANCE, 1, foothold), 0);
  const msg::TerrainEstimate* e = node.onHeightScan(stand.scan(), 0);
  ASSERT_NE(e, nullptr);
  ASSERT_EQ(node.regionCount(), 2);  // right stance (the plan's mode), left landing
  EXPECT_EQ(node.regions()[0].foot, 0);
  EXPECT_EQ(node.regions()[0].role, RegionRole::kStance);
  EXPECT_EQ(node.regions()[1].foot, 1);
  EXPECT_EQ(node.regions()[1].role, RegionRole::kLanding);
  EXPECT_EQ(node.regions()[1].source, RegionSource::kPlan);
  EXPECT_NEAR((node.regions()[1].center - foothold).norm(), 0.0, 1e-12);
  EXPECT_EQ(node.health().fallbacks, 0u);
  // 0.3 s later the plan (landing.plan_timeout 0.25 s) is not used: both feet in contact stand,
  // both land on the nominal step
  for (int k = 0; k < 8; ++k) stand.next();
  node.onRobotState(stand.state(), 0);
  ASSERT_NE(node.onHeightScan(stand.scan(), 0), nullptr);
  ASSERT_EQ(node.regionCount(), 4);
  EXPECT_EQ(node.regions()[2].source, RegionSource::kNominalStep);
  EXPECT_EQ(node.health().fallbacks, 1u);
}

TEST(PerceptionNode, ModesFollowTheInputsAndRecover) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});  // scan_stale = state_stale = 0.25 s
  EXPECT_EQ(node.mode(), NodeMode::kStarting);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_STREQ(node.reason(), "no HeightScan yet");
  stand.next();
  std::int64_t now = 1000 * kMs;
  ASSERT_NE(node.onHeightScan(stand.scan(), now), nullptr);
  EXPECT_EQ(node.mode(), NodeMode::kNoState);
  EXPECT_EQ(node.estimate().plane_count, 0u);  // no feet, no regions; the grid is there
  node.onRobotState(stand.state(), now);
  node.onHeightScan(stand.scan(), now);
  EXPECT_EQ(node.mode(), NodeMode::kOk);
  EXPECT_EQ(node.health().reason.view(), "");
  // the scans stop (wall clock): degraded after scan_stale, with the age in the reason
  node.onRobotState(stand.state(), now + 200 * kMs);
  EXPECT_FALSE(node.checkStale(now + 200 * kMs));
  EXPECT_TRUE(node.checkStale(now + 300 * kMs));
  EXPECT_EQ(node.mode(), NodeMode::kScanStale);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_STREQ(node.reason(), "HeightScan stale: none for 0.30 s");
  // in lockstep a quiet wall clock is no fault
  node.setLockstep(true);
  EXPECT_TRUE(node.checkStale(now + 300 * kMs));
  EXPECT_EQ(node.mode(), NodeMode::kOk);
  node.setLockstep(false);
  // scans return: OK
  stand.next();
  node.onRobotState(stand.state(), now + 400 * kMs);
  node.onHeightScan(stand.scan(), now + 400 * kMs);
  EXPECT_EQ(node.mode(), NodeMode::kOk);
  // the robot state stops while the scans go on
  stand.next();
  node.onHeightScan(stand.scan(), now + 700 * kMs);
  EXPECT_EQ(node.mode(), NodeMode::kStateStale);
  EXPECT_STREQ(node.reason(), "RobotState stale: none for 0.30 s");
  // the scan stream lags the state stream by more than scan_stale in sim time
  msg::RobotState later = stand.state();
  later.header.sim_time_ns += 400 * kMs;
  node.onRobotState(later, now + 700 * kMs);
  EXPECT_TRUE(node.checkStale(now + 700 * kMs));
  EXPECT_EQ(node.mode(), NodeMode::kScanStale);
  EXPECT_NE(std::string(node.reason()).find("of sim time behind RobotState"), std::string::npos);
}

TEST(PerceptionNode, ARestartedPlantClearsTheMap) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  for (int k = 0; k < 5; ++k) {
    stand.next();
    node.onRobotState(stand.state(), 0);
    node.onHeightScan(stand.scan(), 0);
  }
  const int known = node.estimator().map().knownCount();
  ASSERT_GT(known, 100);
  // the same scan again, but from sim time zero: another run
  msg::HeightScan& scan = stand.scan();
  scan.header.sim_time_ns = 0;
  for (std::uint32_t i = 0; i < scan.sample_count; ++i) scan.samples[i].valid = (i % 10 == 0);
  node.onHeightScan(scan, 0);
  EXPECT_LT(node.estimator().map().knownCount(), known / 5);
}

TEST(PerceptionNode, BadInputIsRejectedAndCounted) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  stand.next();
  msg::HeightScan& scan = stand.scan();
  scan.sample_count = 600;  // more than the message holds
  EXPECT_EQ(node.onHeightScan(scan, 0), nullptr);
  msg::RobotState bad = stand.state();
  bad.base_orientation = {0.5, 0.0, 0.0, 0.0};  // not a unit quaternion
  node.onRobotState(bad, 0);
  EXPECT_EQ(node.health().rejected_invalid, 2u);
  EXPECT_EQ(node.mode(), NodeMode::kStarting);
}

TEST(PerceptionNode, GroundTruthModeGivesTheAnalyticPlanes) {
  StandingPlant stand(wave22(), 1.2);
  const AnalyticTruth truth(stand.terrain());
  PerceptionNode node(robotModel(), PerceptionSettings{});
  node.setGroundTruth(&truth);
  stand.next();
  node.onRobotState(stand.state(), 0);
  const msg::TerrainEstimate* e = node.onHeightScan(stand.scan(), 0);
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->ground_truth);
  ASSERT_EQ(e->plane_count, 4u);
  for (std::uint32_t k = 0; k < 4; ++k) {
    const msg::TerrainPlane& p = e->planes[k];
    EXPECT_EQ(p.fit_model, msg::TerrainFitModel::TERRAIN_FIT_GROUND_TRUTH);
    EXPECT_LT(normalErrorDeg(p, stand.terrain()), 1e-6);
    EXPECT_NEAR(p.center[2], stand.terrain().height(p.center[0], p.center[1]), 1e-12);
  }
  for (bool known : e->grid_known) EXPECT_TRUE(known);  // all inside the terrain's extent
}

TEST(PerceptionMessages, EstimateRoundTripsThroughTheInterface) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  stand.next();
  node.onRobotState(stand.state(), 0);
  const msg::TerrainEstimate e = *node.onHeightScan(stand.scan(), 0);
  // the message is the interface's conversion of the node's neutral estimate, and reads back
  interface::TerrainEstimate back;
  interface::readTerrainEstimate(e, back);
  EXPECT_EQ(back.t, e.header.sim_time_ns);
  EXPECT_EQ(back.state_t, e.state_sim_time_ns);
  ASSERT_EQ(back.plane_count, static_cast<int>(e.plane_count));
  ASSERT_EQ(back.plane_count, node.neutralEstimate().plane_count);
  for (int k = 0; k < back.plane_count; ++k) {
    const RegionPlane& p = node.planes()[static_cast<std::size_t>(k)];
    const interface::TerrainPlane& q = back.planes[static_cast<std::size_t>(k)];
    EXPECT_EQ(q.foot, static_cast<std::uint32_t>(p.region.foot));
    EXPECT_EQ(q.role, toMsg(p.region.role));
    EXPECT_EQ(q.center_source, toMsg(p.region.source));
    EXPECT_EQ(q.center.head<2>(), p.region.center);
    EXPECT_EQ(q.normal, p.fit.normal);
    EXPECT_EQ(q.offset, p.fit.offset);
    EXPECT_EQ(q.center.z(), p.fit.height);
    EXPECT_EQ(q.support_count, static_cast<std::uint32_t>(p.fit.support));
    EXPECT_EQ(q.outlier_count, static_cast<std::uint32_t>(p.fit.outliers));
    EXPECT_EQ(q.fit_rms, p.fit.rms);
    EXPECT_EQ(q.normal_std, p.fit.normal_std);
    EXPECT_EQ(q.fit_model, toMsg(p.fit.model, false));
    EXPECT_EQ(q.oldest_sample, p.fit.oldest_ns);
    EXPECT_EQ(q.newest_sample, p.fit.newest_ns);
  }
  msg::TerrainEstimate again{};
  interface::writeTerrainEstimate(back, again);
  again.header.seq = e.header.seq;
  again.header.wall_time_ns = e.header.wall_time_ns;
  again.header.source_id = e.header.source_id;
  EXPECT_EQ(again, e);
  // a consumer does not trust a malformed plane: a flipped normal is a poor fit, a foot or role
  // out of range matches nothing
  interface::TerrainEstimate broken = back;
  const interface::TerrainPlane& first = back.planes[0];
  broken.planes[0].normal = {0.0, 0.0, -1.0};
  EXPECT_EQ(selectPlane(back, first.foot, first.role, first.center, back.t, {}).status,
            PlaneStatus::kOk);
  EXPECT_EQ(selectPlane(broken, first.foot, first.role, first.center, back.t, {}).status,
            PlaneStatus::kPoorFit);
  broken = back;
  broken.planes[0].foot = 7;
  broken.planes[0].role = static_cast<msg::TerrainRegionRole>(9);
  for (int k = 1; k < broken.plane_count; ++k) broken.planes[static_cast<std::size_t>(k)].foot = 7;
  EXPECT_EQ(selectPlane(broken, first.foot, first.role, first.center, back.t, {}).status,
            PlaneStatus::kMissing);
  // the scan view keeps every sample and its validity
  std::array<ScanSample, kMaxScanSamples> buffer{};
  const ScanView view = readHeightScan(stand.scan(), buffer);
  ASSERT_EQ(view.count, static_cast<int>(stand.scan().sample_count));
  for (int i = 0; i < view.count; ++i) {
    EXPECT_EQ(view.samples[i].valid, stand.scan().samples[static_cast<std::size_t>(i)].valid);
    EXPECT_EQ(view.samples[i].position.x(),
              stand.scan().samples[static_cast<std::size_t>(i)].position[0]);
  }
}

// Lockstep (docs/gait.md "Perception in the handshake"): a scan of tick k is fused with the state
// of tick k and the newest plan of a tick before k (not the plan of tick k, made at the same time);
// a plan announced for a tick before k is waited for; the estimate and the ack announce the next
// scan's tick.
TEST(PerceptionNode, InLockstepFusesAScanWithThePlanOfAnEarlierTickAndAcksIt) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  node.setLockstep(true);
  stand.next();
  stand.next();
  const std::uint64_t tick = stand.state().tick;
  ASSERT_GE(tick, 80u);
  stand.scan().tick = tick;
  stand.scan().next_tick = tick + 40;
  EXPECT_FALSE(node.inputsReadyFor(tick));  // no state of the scan's tick yet
  node.onRobotState(stand.state(), 0);
  EXPECT_TRUE(node.inputsReadyFor(tick));
  auto plan = std::make_unique<msg::LocomotionPlan>();
  auto planOf = [&](std::uint64_t observed, double x) {
    *plan = msg::LocomotionPlan{};
    plan->observation_tick = observed;
    plan->next_observation_tick = observed + 20;
    plan->header.sim_time_ns = static_cast<std::int64_t>(observed) * kMs;
    plan->contact_mode = msg::ContactMode::CONTACT_RIGHT_STANCE;
    plan->next_footstep_count = 1;
    plan->next_footsteps[0].foot = 1;
    plan->next_footsteps[0].position = {x, 0.1, 0.0};
    return *plan;
  };
  node.onPlan(planOf(tick - 40, 1.30), 0);  // announces tick - 20, before the scan: owed
  EXPECT_FALSE(node.inputsReadyFor(tick));
  node.onPlan(planOf(tick - 20, 1.35), 0);
  EXPECT_TRUE(node.inputsReadyFor(tick));
  node.onPlan(planOf(tick, 1.40), 0);  // the plan of the scan's own tick came first
  const msg::TerrainEstimate* e = node.onHeightScan(stand.scan(), 0);
  ASSERT_NE(e, nullptr);
  const msg::TerrainPlane* landing =
      findPlane(*e, 1, msg::TerrainRegionRole::TERRAIN_REGION_LANDING);
  ASSERT_NE(landing, nullptr);
  EXPECT_NEAR(landing->center[0], 1.35, 1e-9);  // the plan of tick - 20, not of tick
  EXPECT_EQ(e->scan_tick, tick);
  EXPECT_EQ(e->next_scan_tick, tick + 40);
  EXPECT_EQ(node.ack().tick, tick);
  EXPECT_EQ(node.ack().next_tick, tick + 40);
  EXPECT_EQ(std::string(node.ack().service.view()), "perception");
  // realtime: the newest plan, and nothing is waited for
  PerceptionNode realtime(robotModel(), PerceptionSettings{});
  EXPECT_TRUE(realtime.inputsReadyFor(tick));
  realtime.onRobotState(stand.state(), 0);
  realtime.onPlan(planOf(tick, 1.40), 0);
  e = realtime.onHeightScan(stand.scan(), 0);
  ASSERT_NE(e, nullptr);
  landing = findPlane(*e, 1, msg::TerrainRegionRole::TERRAIN_REGION_LANDING);
  ASSERT_NE(landing, nullptr);
  EXPECT_NEAR(landing->center[0], 1.40, 1e-9);
  EXPECT_EQ(e->next_scan_tick, 0u);
}

}  // namespace
