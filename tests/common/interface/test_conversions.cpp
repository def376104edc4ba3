// Every conversion of stride::interface round-trips: message -> neutral -> message gives the
// message back, field for field (the generated operator== compares every field), for messages
// filled with a distinct value in every field (the conformance pattern) and then restricted to the
// values the neutral types can hold (feet 0/1, the contact modes a knot can have).
#include <gtest/gtest.h>

#include "stride/interface/command.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/lockstep.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/state.hpp"
#include "stride/interface/terrain.hpp"
#include "stride/model/layout.hpp"
#include "stride/msg/test_pattern.hpp"

namespace {

namespace ifc = stride::interface;
namespace msg = stride::msg;
namespace layout = stride::model::layout;

template <class M>
M pattern(std::uint32_t seed) {
  M m{};
  std::uint32_t k = 0;
  msg::fillPattern(m, seed, k);
  return m;
}

// the bus stamps these; the conversions leave them alone
template <class M>
void copyBusFields(const M& from, M& to) {
  to.header.seq = from.header.seq;
  to.header.wall_time_ns = from.header.wall_time_ns;
  to.header.source_id = from.header.source_id;
}

TEST(Conversions, RobotStateRoundTripsAndNamesTheSlicesOfQAndV) {
  const msg::RobotState in = pattern<msg::RobotState>(3);
  ifc::MeasuredState s;
  ifc::readRobotState(in, s);
  EXPECT_EQ(s.seq, in.header.seq);
  EXPECT_EQ(s.t, in.header.sim_time_ns);
  EXPECT_EQ(layout::basePosition(s.q)(2), in.base_position[2]);
  EXPECT_EQ(layout::baseQuaternionCoeffs(s.q)(0), in.base_orientation[0]);  // w first
  EXPECT_EQ(layout::jointPosition(s.q, 17), in.joint_position[17]);
  EXPECT_EQ(layout::baseAngularVelocity(s.v)(1), in.base_angular_velocity[1]);
  EXPECT_EQ(layout::jointVelocity(s.v, 0), in.joint_velocity[0]);
  EXPECT_EQ(s.normal_force[1], in.foot_normal_force[1]);
  msg::RobotState out{};
  copyBusFields(in, out);
  ifc::writeRobotState(s, out);
  EXPECT_EQ(out, in);
}

TEST(Conversions, JointCommandRoundTrips) {
  const msg::JointCommand in = pattern<msg::JointCommand>(5);
  ifc::JointCommandData c;
  ifc::readJointCommand(in, c);
  EXPECT_EQ(c.state_seq, in.state_seq);
  msg::JointCommand out{};
  copyBusFields(in, out);
  ifc::writeJointCommand(c, out);
  EXPECT_EQ(out, in);
}

TEST(Conversions, VelocityCommandRoundTripsWithItsEffectiveTime) {
  for (const auto g : {msg::GaitRequest::GAIT_REQUEST_AUTO, msg::GaitRequest::GAIT_REQUEST_STEP,
                       msg::GaitRequest::GAIT_REQUEST_STAND}) {
    msg::VelocityCommand in = pattern<msg::VelocityCommand>(7);
    in.gait = g;
    ifc::VelocityCommand c;
    ifc::readVelocityCommand(in, c);
    EXPECT_EQ(c.effective, in.header.sim_time_ns);
    msg::VelocityCommand out{};
    copyBusFields(in, out);
    ifc::writeVelocityCommand(c, out);
    EXPECT_EQ(out, in);
  }
}

msg::LocomotionPlan validPlan(std::uint32_t seed) {
  msg::LocomotionPlan in = pattern<msg::LocomotionPlan>(seed);
  in.knot_count = 15;
  for (std::size_t k = 0; k < in.knots.size(); ++k) {
    if (k >= in.knot_count) {
      in.knots[k] = msg::SrbKnot{};
      continue;
    }
    in.knots[k].contact_mode = k % 3 == 0   ? msg::ContactMode::CONTACT_RIGHT_STANCE
                               : k % 3 == 1 ? msg::ContactMode::CONTACT_LEFT_STANCE
                                            : msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
  }
  in.contact_mode = msg::ContactMode::CONTACT_LEFT_STANCE;
  in.current_stance.foot = 1;
  in.next_footstep_count = 2;
  in.next_footsteps[0].foot = 0;
  in.next_footsteps[1].foot = 1;
  in.stats.status = msg::SolveStatus::SOLVE_MAX_ITERATIONS;
  return in;
}

TEST(Conversions, PlanRoundTrips) {
  const msg::LocomotionPlan in = validPlan(11);
  ifc::Plan p;
  ifc::readPlan(in, p);
  EXPECT_EQ(p.knot_count, 15);
  EXPECT_EQ(p.knots[0].stance_foot, 0);
  EXPECT_EQ(p.knots[2].stance_foot, ifc::kDoubleSupport);
  EXPECT_EQ(p.next_observation_tick, in.next_observation_tick);
  msg::LocomotionPlan out{};
  copyBusFields(in, out);
  ifc::writePlan(p, out);
  out.header.sim_time_ns = in.header.sim_time_ns;  // the plan's header time is its observation's
  EXPECT_EQ(out, in);
}

TEST(Conversions, GaitStateRoundTrips) {
  for (const auto mode : {msg::GaitMode::GAIT_STANDING, msg::GaitMode::GAIT_WEIGHT_SHIFT,
                          msg::GaitMode::GAIT_WALKING}) {
    msg::GaitState in = pattern<msg::GaitState>(13);
    in.mode = mode;
    in.stance_foot = 1;
    in.contact_mode = mode == msg::GaitMode::GAIT_WALKING
                          ? msg::ContactMode::CONTACT_LEFT_STANCE
                          : msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
    in.last_touchdown.foot = 0;
    in.last_touchdown.kind = msg::TouchdownKind::TOUCHDOWN_LATE;
    ifc::GaitState g;
    ifc::readGaitState(in, g);
    EXPECT_EQ(g.singleSupport(), mode == msg::GaitMode::GAIT_WALKING);
    msg::GaitState out{};
    copyBusFields(in, out);
    ifc::writeGaitState(g, out);
    EXPECT_EQ(out, in);
  }
}

TEST(Conversions, TerrainEstimateRoundTrips) {
  msg::TerrainEstimate in = pattern<msg::TerrainEstimate>(17);
  in.plane_count = 3;
  in.grid_rows = 32;
  in.grid_cols = 20;
  ifc::TerrainEstimate t;
  ifc::readTerrainEstimate(in, t);
  msg::TerrainEstimate out{};
  copyBusFields(in, out);
  ifc::writeTerrainEstimate(t, out);
  EXPECT_EQ(out, in);
}

TEST(Conversions, TheTerrainGridIsIndexedAroundCellCentres) {
  // grid_origin is the centre of cell (0, 0) (IDL): a point within half a cell of a centre is in
  // that cell
  ifc::TerrainEstimate t;
  t.grid_origin = {1.0, -0.5};
  t.grid_resolution = 0.08;
  t.grid_rows = 4;
  t.grid_cols = 3;
  t.grid_known[0] = true;
  t.grid_height[0] = 0.01f;
  t.grid_known[1 * 3 + 2] = true;  // row 1, col 2
  t.grid_height[1 * 3 + 2] = 0.02f;
  EXPECT_NEAR(t.gridHeight(1.0 - 0.039, -0.5 + 0.039).value_or(-1.0), 0.01, 1e-7);
  EXPECT_FALSE(t.gridHeight(1.0 - 0.041, -0.5).has_value());  // outside the grid
  EXPECT_NEAR(t.gridHeight(1.08 + 0.03, -0.5 + 0.16 - 0.03).value_or(-1.0), 0.02, 1e-7);
  EXPECT_FALSE(t.gridHeight(1.08, -0.5 + 0.08).has_value());  // row 1, col 1: unknown
}

TEST(Conversions, LockstepAckRoundTrips) {
  msg::LockstepAck in = pattern<msg::LockstepAck>(19);
  ifc::LockstepAckData a;
  ifc::readLockstepAck(in, a);
  msg::LockstepAck out{};
  copyBusFields(in, out);
  out.header.sim_time_ns = in.header.sim_time_ns;
  ifc::writeLockstepAck(a, out);
  EXPECT_EQ(out, in);
}

TEST(Plan, TheWrenchKnotIsContactConsistent) {
  ifc::Plan p;
  p.horizon_start = 1'000'000'000;
  p.knot_dt = 0.04;
  p.knot_count = 6;
  // the plan expected the touchdown (right → left) at knot 3
  for (int k = 0; k < 6; ++k) p.knots[static_cast<std::size_t>(k)].stance_foot = k < 3 ? 0 : 1;
  const ifc::TimeNs t_knot2 = p.horizon_start + ifc::toNanoseconds(2 * 0.04) + 1000;
  EXPECT_EQ(p.knotAt(t_knot2), 2);
  EXPECT_EQ(p.knotAt(t_knot2, 0), 2);
  // an early touchdown: the left foot stands at knot 2's time; it gets the first knot planned for
  // it
  EXPECT_EQ(p.knotAt(t_knot2, 1), 3);
  // a late touchdown: the right foot still stands at knot 4's time; it keeps its last knot
  EXPECT_EQ(p.knotAt(p.horizon_start + ifc::toNanoseconds(4 * 0.04), 0), 2);
  // exactly on a knot's time (the ns rounding of k·T_s) selects that knot
  EXPECT_EQ(p.knotAt(p.horizon_start + ifc::toNanoseconds(3 * 0.04)), 3);
  EXPECT_EQ(p.horizonEnd(), p.horizon_start + ifc::toNanoseconds(0.24));
  EXPECT_EQ(p.knotAt(p.horizonEnd() + 1), 5);  // clamped
}

TEST(VelocityCommandSchedule, AppliesEachCommandFromItsEffectiveTime) {
  ifc::VelocityCommandSchedule s;
  EXPECT_TRUE(s.at(0).isStill());  // before any: standing still
  ifc::VelocityCommand a;
  a.vx = 0.4;
  a.effective = 2'000'000'000;
  s.receive(a);  // published ahead of its time
  EXPECT_TRUE(s.at(1'999'999'999).isStill());
  EXPECT_DOUBLE_EQ(s.at(2'000'000'000).vx, 0.4);
  ifc::VelocityCommand b;
  b.vx = 0.1;
  b.effective = 0;  // a tool's command: at once
  s.receive(b);
  EXPECT_DOUBLE_EQ(s.at(2'000'000'001).vx, 0.1);
  // a newer word with an earlier effective time cancels a later pending one
  ifc::VelocityCommand c, d;
  c.vx = 0.3;
  c.effective = 5'000'000'000;
  d.vx = 0.2;
  d.effective = 4'000'000'000;
  s.receive(c);
  s.receive(d);
  EXPECT_EQ(s.pendingCount(), 1);
  EXPECT_DOUBLE_EQ(s.at(6'000'000'000).vx, 0.2);
}

TEST(PeriodicSchedule, IsDueOncePerPeriodWithoutCatchingUpABacklog) {
  ifc::PeriodicSchedule p(20'000'000);
  EXPECT_TRUE(p.due(0));
  EXPECT_FALSE(p.due(19'999'999));
  EXPECT_TRUE(p.due(20'000'000));
  EXPECT_FALSE(p.due(20'000'001));
  EXPECT_TRUE(p.due(100'000'000));  // a long gap: due once, then a period after it
  EXPECT_FALSE(p.due(110'000'000));
  EXPECT_TRUE(p.due(120'000'000));
}

TEST(AckGate, WaitsForAServiceOnlyAtTheTicksItAnnounced) {
  ifc::AckGate gate;
  gate.setServices({"mpc"});
  EXPECT_FALSE(gate.satisfied(0));  // nothing heard: it owes the first tick
  EXPECT_EQ(gate.missing(0), "mpc");
  gate.receive(0, "mpc", 20);
  EXPECT_TRUE(gate.satisfied(0));
  for (std::uint64_t t = 1; t < 20; ++t) EXPECT_TRUE(gate.satisfied(t)) << t;
  EXPECT_FALSE(gate.satisfied(20));
  gate.receive(20, "other", 40);  // not on the list: ignored
  EXPECT_FALSE(gate.satisfied(20));
  gate.receive(20, "mpc", 0);  // 0: wait for it at every tick
  EXPECT_TRUE(gate.satisfied(20));
  EXPECT_FALSE(gate.satisfied(21));
  EXPECT_THROW(gate.setServices(std::vector<std::string>(9, "x")), std::invalid_argument);
}

TEST(AckGate, ADroppedServiceOwesNothingUntilItAcksAgain) {
  ifc::AckGate gate;
  gate.setServices({"mpc", "wmg"});
  gate.receive(0, "mpc", 20);
  gate.receive(0, "wmg", 20);
  EXPECT_FALSE(gate.satisfied(20));
  EXPECT_FALSE(gate.drop("nobody"));
  EXPECT_TRUE(gate.drop("mpc"));  // the plant gave up waiting for it (it died)
  EXPECT_TRUE(gate.dropped("mpc"));
  EXPECT_EQ(gate.missing(20), "wmg");  // the others are still waited for
  gate.receive(20, "wmg", 40);
  for (std::uint64_t t = 20; t < 40; ++t) EXPECT_TRUE(gate.satisfied(t)) << t;
  // a restarted mpc acks the tick it saw: waited for again from the tick it announces
  gate.receive(33, "mpc", 53);
  EXPECT_FALSE(gate.dropped("mpc"));
  EXPECT_FALSE(gate.satisfied(40));  // wmg
  gate.receive(40, "wmg", 60);
  EXPECT_TRUE(gate.satisfied(52));
  EXPECT_FALSE(gate.satisfied(53));
  EXPECT_EQ(gate.missing(53), "mpc");
}

TEST(ScheduledInput, ReportsAnAnnouncedMessageThatHasNotArrived) {
  ifc::ScheduledInput in;
  EXPECT_FALSE(in.missingFor(5));  // nothing announced yet
  in.received(0, 20);
  EXPECT_FALSE(in.missingFor(20));  // the plan of tick 20 is used from tick 21
  EXPECT_TRUE(in.missingFor(21));
  in.received(20, 40);
  EXPECT_FALSE(in.missingFor(21));
  in.received(40, 0);  // realtime: no promise
  EXPECT_FALSE(in.missingFor(1000));
}

}  // namespace
