// An estimate of the external wrench acting on the robot about its CoM, from the centroidal
// momentum (not in the paper; docs/wbc.md "External wrench observer").
//
// The task-space QP predicts the rate of the centroidal momentum its answer produces,
// ḣ_G = A_G q̈ + Ȧ_G q̇, under the contacts it assumes and no external wrench. When the plant
// applies the QP's torques and the contacts hold as modelled, the measured rate differs from that
// prediction only by the external wrench (and the model's error):
//   W_ext ≈ (h_G(t + dt) − h_G(t)) / dt − ḣ_G,predicted(t).
// The estimate is that innovation through a first-order low-pass filter (time constant T_f). It is
// not updated while a contact the QP does not know about is possible (the swing foot touching the
// ground, the first ticks after a touchdown) or after a failed QP, and it is bounded.
// The controller's QP does not use it (the paper's eq. (17) has no such term); the planners do.
#pragma once

#include <Eigen/Core>

namespace stride::wbc {

struct WrenchObserverSettings {
  bool enabled{true};
  double time_constant{0.1};          // s, T_f
  double gate_after_touchdown{0.04};  // s without updates after a touchdown
  double max_force{300.0};            // N, bound of each component's magnitude
  double max_torque{100.0};           // N m
};

class ExternalWrenchObserver {
 public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;

  explicit ExternalWrenchObserver(WrenchObserverSettings settings = {}) : settings_(settings) {}

  /// One tick: the measured centroidal momentum now, and what the last tick's QP predicted for its
  /// rate. `trusted` false (an unmodelled contact possible, a failed QP) holds the estimate.
  void update(double t, const Vector6d& h_G, bool trusted);
  /// After the QP of this tick: the rate it predicts, A_G q̈ + Ȧ_G q̇.
  void predict(double t, const Vector6d& h_G, const Vector6d& h_G_rate);
  void reset();

  /// [F; τ] about the CoM, world axes.
  [[nodiscard]] const Vector6d& estimate() const { return estimate_; }
  [[nodiscard]] Eigen::Vector3d force() const { return estimate_.head<3>(); }
  [[nodiscard]] Eigen::Vector3d torque() const { return estimate_.tail<3>(); }

 private:
  WrenchObserverSettings settings_;
  Vector6d estimate_{Vector6d::Zero()};
  Vector6d h_prev_{Vector6d::Zero()};
  Vector6d rate_predicted_{Vector6d::Zero()};
  double t_prev_{0.0};
  bool have_prediction_{false};
};

}  // namespace stride::wbc
