// The gait: one event-based state machine for the whole stack (the paper's Sec. IV-A: "An
// event-based finite state machine … A touchdown event is declared when the swing foot hits the
// ground"), and its message.
//
// One service owns the machine: the whole-body controller, which answers every RobotState at the
// plant's rate and so sees every contact the moment it happens. It publishes a GaitState for each
// RobotState it answers. The planners (MPC, WMG, H-LIP) build their contact schedule (the paper's
// η, the stages of δc) from the GaitState of the state they plan from, so the stance they plan for
// is the stance the controller tracks (docs/gait.md says why this and not two copies of the
// machine).
//
//   standing ──(walk requested, a planner ready)──▶ weight shift ──(shift_duration)──▶ walking
//   walking: single support on stance_foot; the swing foot lands when
//     - it is in contact with a normal force ≥ touchdown_force for touchdown_ticks ticks, after at
//       least min_swing_fraction·T_st of swing: early (before the scheduled touchdown
//       stance_start + T_st), on time (within on_time_tolerance) or late;
//     - or, when no contact came, max_descent_time after the scheduled touchdown: forced.
//     While late, late_descent tells the controller to keep the foot descending.
//   At a touchdown the stance switches to the landed foot and stance_start is the event's time.
//   walking ──(stand requested, or still for stop_after_steps steps)──▶ standing (at a touchdown)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "stride/interface/command.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

enum class GaitMode : std::uint8_t { kStanding, kWeightShift, kWalking };
enum class TouchdownKind : std::uint8_t { kNone, kEarly, kOnTime, kLate, kForced };
[[nodiscard]] const char* toString(GaitMode mode);
[[nodiscard]] const char* toString(TouchdownKind kind);

/// deploy/config/gait.yaml: the gait's timing and its touchdown detection.
struct GaitSettings {
  double T_st{0.38};  // s, stance duration (Table I)
  // touchdown detection
  double min_swing_fraction{0.5};  // of T_st, before which contact is not a touchdown
  double touchdown_force{15.0};    // N, normal force that counts as contact
  int touchdown_ticks{2};          // consecutive ticks of contact
  double on_time_tolerance{0.01};  // s, |t − scheduled| within which a touchdown is on time
  double max_descent_time{0.15};   // s after the scheduled touchdown before the switch is forced
  double descent_speed{0.3};       // m/s, the late swing foot's descent along −n (the controller)
  // start and stop
  double weight_shift_duration{0.5};  // s of double support before the first lift-off
  int first_stance_foot{0};           // 0 right, 1 left (when the command does not choose)
  int stop_after_steps{4};            // steps in place at zero velocity before standing (kAuto)
  double still_tolerance{0.01};       // m/s and rad/s under which the command counts as still

  [[nodiscard]] TimeNs stanceNs() const { return toNanoseconds(T_st); }
};

/// Loads a gait settings file; every key optional (defaults above), unknown keys and bad values
/// are errors naming file, key and value (stride::app::ConfigError).
[[nodiscard]] GaitSettings loadGaitSettings(const std::string& path);
/// deploy/config/gait.yaml of the source tree ($STRIDE_GAIT_CONFIG overrides).
[[nodiscard]] std::string defaultGaitConfigPath();

struct TouchdownEvent {
  int foot{0};
  TouchdownKind kind{TouchdownKind::kNone};
  std::uint64_t tick{0};
  TimeNs time{0};                       // detection (= the new stance's start)
  TimeNs planned_time{0};               // the swing's scheduled touchdown
  TimeNs liftoff_time{0};               // when that foot lifted off
  Vec3 planned_position{Vec3::Zero()};  // the foothold aimed at, W
  Vec3 actual_position{Vec3::Zero()};   // the sole at touchdown, W
};

struct GaitState {
  std::uint64_t state_seq{0};  // the RobotState it was computed from
  std::uint64_t tick{0};
  TimeNs t{0};
  GaitMode mode{GaitMode::kStanding};
  int stance_foot{0};      // single support: the stance foot; double support: the first stance foot
  TimeNs stance_start{0};  // single support: its touchdown (or the first lift-off)
  TimeNs planned_touchdown{0};  // single support: stance_start + T_st; weight shift: lift-off
  double stance_duration{0.38};
  Vec3 stance_foot_position{Vec3::Zero()};  // the stance sole at its touchdown
  double stance_foot_yaw{0.0};
  Vec3 stance_surface_normal{Vec3::UnitZ()};
  bool late_descent{false};
  std::uint64_t steps{0};
  std::uint64_t early_touchdowns{0};
  std::uint64_t on_time_touchdowns{0};
  std::uint64_t late_touchdowns{0};
  std::uint64_t forced_touchdowns{0};
  TouchdownEvent last_touchdown{};
  Vec3 external_force{Vec3::Zero()};   // the controller's estimate about the CoM, W (N)
  Vec3 external_torque{Vec3::Zero()};  // N m

  [[nodiscard]] bool singleSupport() const { return mode == GaitMode::kWalking; }
  /// The swinging foot in single support, −1 in double support.
  [[nodiscard]] int swingFoot() const { return singleSupport() ? 1 - stance_foot : -1; }
  /// Whether `foot` carries load in this state.
  [[nodiscard]] bool inStance(int foot) const { return !singleSupport() || foot == stance_foot; }
};

/// The surface normal under a line foot from its sole rotation: the foot's line fixes the slope
/// along it; its roll about that line says nothing about the ground, so the plane is level across.
[[nodiscard]] Vec3 lineFootNormal(const Eigen::Matrix3d& R_WF);

void readGaitState(const msg::GaitState& in, GaitState& out);
/// Fills every field but header.seq, header.wall_time_ns and header.source_id.
void writeGaitState(const GaitState& in, msg::GaitState& out);

/// What the machine looks at, once per RobotState.
struct GaitInputs {
  std::uint64_t state_seq{0};
  std::uint64_t tick{0};
  TimeNs t{0};
  std::array<bool, 2> contact{};
  std::array<double, 2> normal_force{};
  std::array<Vec3, 2> sole_position{Vec3::Zero(), Vec3::Zero()};  // sole frames, W
  std::array<Eigen::Matrix3d, 2> sole_rotation{Eigen::Matrix3d::Identity(),
                                               Eigen::Matrix3d::Identity()};
  VelocityCommand command{};
  bool planner_ready{false};        // a plan is at hand (walking does not start without one)
  Vec3 swing_target{Vec3::Zero()};  // the swing foot's foothold now (for the touchdown record)
};

class GaitStateMachine {
 public:
  explicit GaitStateMachine(GaitSettings settings = {});

  /// Advances the machine to the inputs' tick and returns its state.
  const GaitState& update(const GaitInputs& in);
  [[nodiscard]] const GaitState& state() const { return state_; }
  [[nodiscard]] const GaitSettings& settings() const { return settings_; }
  /// Back to standing, counters kept (e.g. when the controller falls back to standing balance).
  void stand(const GaitInputs& in);

 private:
  void beginStance(const GaitInputs& in, int foot, TimeNs start);
  void touchdown(const GaitInputs& in, TouchdownKind kind);
  [[nodiscard]] bool wantsToWalk(const VelocityCommand& c) const;
  [[nodiscard]] int firstStanceFoot(const VelocityCommand& c) const;

  GaitSettings settings_;
  GaitState state_{};
  bool started_{false};
  int contact_ticks_{0};  // consecutive ticks the swing foot met the touchdown test
  int still_steps_{0};    // steps taken since the command became still (kAuto)
  TimeNs swing_liftoff_{0};
};

}  // namespace stride::interface
