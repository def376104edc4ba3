// stride-mpc: the orientation-aware MPC planner as a bus service (services/mpc/src/node.cpp holds
// the logic; this is the bus loop).
//
//   stride-mpc [--config deploy/config/mpc.yaml] [--gait deploy/config/gait.yaml] [--rate HZ]
//              [--duration S] [--dds fast|cyclone|inproc] [--domain N] [--model URDF]
//              [--scenario FILE (accepted, unused)] [--terrain-source stance_plane|estimate]
//              [--delay-compensation S]
//
// Subscribes SimClock, RobotState, GaitState, VelocityCommand and TerrainEstimate; publishes
// LocomotionPlan, LockstepAck (lockstep) and ServiceHealth. In lockstep it plans every 1/rate of
// sim time and the plant waits for its ack; in realtime every 1/rate of wall time. Exit codes
// (stride/app/exit_codes.hpp): 0 stopped, 1 internal error, 2 bad input.
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>

#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/interface/plant_run.hpp"
#include "stride/interface/time.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/node.hpp"
#include "stride/mpc/settings.hpp"

namespace {

std::string defaultConfig() { return stride::app::configPath("mpc.yaml"); }

}  // namespace

int main(int argc, char** argv) {
  using namespace stride;
  app::CommandLine cli("stride-mpc",
                       "[--config FILE] [--gait FILE] [--rate HZ] [--duration S]\n"
                       "                  [--dds fast|cyclone|inproc] [--domain N] [--model URDF]\n"
                       "                  [--terrain-source stance_plane|estimate]\n"
                       "                  [--delay-compensation S]");
  cli.option("config").option("gait").option("rate").option("duration").option("dds");
  cli.option("domain").option("model").option("scenario").option("terrain-source");
  cli.option("delay-compensation");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  mpc::MpcSettings settings;
  interface::GaitSettings gait;
  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<bus::Participant> participant;
  double duration = 0.0;
  try {
    settings = mpc::loadMpcSettings(cli.value("config", defaultConfig()));
    if (cli.has("rate")) {
      settings.rate_hz = cli.number("rate", settings.rate_hz);
      mpc::validateMpcSettings(settings, "--rate");
    }
    if (cli.has("terrain-source")) {
      // mpc.yaml's terrain_source for this run (deploy/launch.sh --arg
      // mpc=--terrain-source=estimate with perception; docs/perception.md)
      const std::string source = *cli.value("terrain-source");
      if (source == "estimate") {
        settings.terrain_source = mpc::TerrainSource::kEstimate;
      } else if (source == "stance_plane") {
        settings.terrain_source = mpc::TerrainSource::kStancePlane;
      } else {
        throw app::ConfigError("--terrain-source = '" + source +
                               "': expected stance_plane or estimate");
      }
    }
    if (cli.has("delay-compensation")) {
      // mpc.yaml's delay_compensation_s for this run: the one-way plan delay to predict over
      settings.delay_compensation_s =
          cli.seconds("delay-compensation", settings.delay_compensation_s);
      mpc::validateMpcSettings(settings, "--delay-compensation");
    }
    gait = interface::loadGaitSettings(cli.value("gait", interface::defaultGaitConfigPath()));
    duration = cli.seconds("duration", 0.0);
    robot = std::make_unique<model::RobotModel>(
        model::loadRobotModel(cli.value("model", model::defaultModelPath())));
    participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                        .domain_id = bus::domainFromArgs(argc, argv),
                                        .name = "mpc"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-mpc: %s\n", e.what());
    return app::kExitBadInput;
  }

  try {
    namespace topics = bus::topics;
    auto node = std::make_unique<mpc::MpcNode>(settings, gait, *robot);
    bus::Reader<msg::SimClock> clock_in(*participant, topics::kSimClock);
    bus::Reader<msg::RobotState> state_in(*participant, topics::kRobotState);
    bus::Reader<msg::GaitState> gait_in(*participant, topics::kGaitState);
    bus::Reader<msg::VelocityCommand> command_in(*participant, topics::kVelocityCommand);
    bus::Reader<msg::TerrainEstimate> terrain_in(*participant, topics::kTerrainEstimate);
    bus::Writer<msg::LocomotionPlan> plan_out(*participant, topics::kLocomotionPlan);
    bus::Writer<msg::LockstepAck> ack_out(*participant, topics::kLockstepAck);
    bus::Writer<msg::ServiceHealth> health_out(*participant, topics::kServiceHealth);
    if (settings.delay_compensation_s > 0.0)
      std::fprintf(stderr,
                   "stride-mpc: delay compensation: planning from the state predicted %.1f ms "
                   "ahead of each observation\n",
                   settings.delay_compensation_s * 1e3);
    std::fprintf(stderr, "stride-mpc: planning at %.1f Hz on %s, domain %d\n", settings.rate_hz,
                 std::string(bus::toString(participant->vendor())).c_str(),
                 participant->domainId());

    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / settings.rate_hz));
    const auto start = Clock::now();
    auto next_realtime = start;
    auto last_health = start - std::chrono::seconds(10);
    bool clock_seen = false;
    msg::SimClock clock;
    msg::RobotState state;
    msg::GaitState gait_msg;
    msg::VelocityCommand command;
    msg::TerrainEstimate terrain;
    // a restarted plant starts at tick 0 again: start over with a fresh node (docs/reliability.md)
    interface::PlantRunWatch plant_runs;
    std::uint64_t plant_restarts = 0;
    auto takeState = [&](const msg::RobotState& s) {
      if (plant_runs.newRun(s.tick, interface::wallNowNs())) {
        std::fprintf(stderr,
                     "stride-mpc: a new plant run (tick %llu after tick %llu and %.1f s without a "
                     "RobotState): starting over\n",
                     static_cast<unsigned long long>(s.tick),
                     static_cast<unsigned long long>(plant_runs.previousTick()),
                     plant_runs.silenceS());
        node = std::make_unique<mpc::MpcNode>(settings, gait, *robot);
        if (clock_seen) node->onSimClock(clock);  // lockstep or realtime: the same plant's
        ++plant_restarts;
      }
      node->onRobotState(s, interface::wallNowNs());
    };
    auto take = [&] {
      if (clock_in.takeLatest(clock)) {
        node->onSimClock(clock);
        clock_seen = true;
      }
      if (command_in.takeLatest(command)) node->onVelocityCommand(command);
      if (terrain_in.takeLatest(terrain)) node->onTerrain(terrain);
      if (gait_in.takeLatest(gait_msg)) node->onGaitState(gait_msg);
      if (state_in.takeLatest(state)) takeState(state);
    };
    while (!stop.requested()) {
      const auto now = Clock::now();
      if (duration > 0.0 && now - start >= std::chrono::duration<double>(duration)) break;
      bool published = false;
      if (clock_seen && node->lockstep()) {
        // sim time: solve as soon as the due tick's state and gait are in
        take();
        if (node->step(interface::wallNowNs())) {
          published = plan_out.write(node->planMessage());
          (void)ack_out.write(node->ackMessage());
        } else if (node->takeRepeatOwed()) {
          // the plant re-sent a state this node answered: a late-matched reader missed the answer
          published = plan_out.write(node->planMessage());
          (void)ack_out.write(node->ackMessage());
        } else if (!node->readyToSolve()) {
          // wait for the next input without spinning
          if (state_in.waitFor(state, std::chrono::milliseconds(1))) takeState(state);
          if (gait_in.takeLatest(gait_msg)) node->onGaitState(gait_msg);
        }
      } else {
        // wall time: one cycle per period on the newest inputs
        std::this_thread::sleep_until(next_realtime);
        take();
        if (clock_seen && node->step(interface::wallNowNs()))
          published = plan_out.write(node->planMessage());
        next_realtime += period;
        if (next_realtime < Clock::now()) next_realtime = Clock::now();  // no backlog
      }
      (void)published;
      if (node->healthChanged() || Clock::now() - last_health >= std::chrono::seconds(1)) {
        last_health = Clock::now();
        const auto s = state_in.status(), g = gait_in.status(), c = command_in.status(),
                   t = terrain_in.status();
        node->setBusCounters(
            s.rejected_invalid + g.rejected_invalid + c.rejected_invalid + t.rejected_invalid,
            s.deadline_missed + g.deadline_missed + plan_out.status().deadline_missed);
        (void)health_out.write(node->health());
      }
    }
    {
      const auto s = state_in.status(), g = gait_in.status(), c = command_in.status(),
                 t = terrain_in.status();
      node->setBusCounters(
          s.rejected_invalid + g.rejected_invalid + c.rejected_invalid + t.rejected_invalid,
          s.deadline_missed + g.deadline_missed + plan_out.status().deadline_missed);
    }
    const auto& h = node->health();
    std::fprintf(stderr,
                 "stride-mpc: stopped: %llu solves, %llu plans out, %llu fallbacks, %llu solver "
                 "failures, %llu terrain fallbacks, %llu rejected, %llu new plant runs\n",
                 static_cast<unsigned long long>(node->solves()),
                 static_cast<unsigned long long>(h.messages_out),
                 static_cast<unsigned long long>(h.fallbacks),
                 static_cast<unsigned long long>(h.solver_failures),
                 static_cast<unsigned long long>(node->terrainFallbacks()),
                 static_cast<unsigned long long>(h.rejected_invalid),
                 static_cast<unsigned long long>(plant_restarts));
    return app::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-mpc: %s\n", e.what());
    return app::kExitFailure;
  }
}
