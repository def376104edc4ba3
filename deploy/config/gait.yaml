# The gait state machine (common/interface, stride/interface/gait.hpp), one file for every service
# that needs the gait's timing: the whole-body controller runs the machine, the planners build their
# contact schedule from its state. The paper fixes only T_st (Table I) and "an event-based finite
# state machine" (Sec. IV-A); the rest is stride's choice (docs/gait.md).
T_st: 0.38                  # s, single-support stance duration (Table I)

touchdown:
  min_swing_fraction: 0.5   # of T_st: contact earlier than this in the swing is not a touchdown
  force: 15.0               # N of normal force on the swing foot that counts as contact
  ticks: 2                  # consecutive plant ticks of such contact
  on_time_tolerance: 0.01   # s: a touchdown within this of the schedule is on time
  max_descent_time: 0.15    # s past the scheduled touchdown before the switch is forced
  descent_speed: 0.3        # m/s the late swing foot keeps descending at

start:
  weight_shift_duration: 0.8  # s of double support before the first lift-off
  first_stance_foot: right    # when the command does not choose (a lateral or turning command
                              # swings the foot on its side first)

stop:
  after_steps: 4            # steps in place at zero velocity (request auto) before standing
  still_tolerance: 0.01     # m/s, rad/s below which the command counts as zero
