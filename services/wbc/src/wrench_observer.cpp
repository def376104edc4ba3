#include "stride/wbc/wrench_observer.hpp"

#include <algorithm>

namespace stride::wbc {

void ExternalWrenchObserver::predict(double t, const Vector6d& h_G, const Vector6d& h_G_rate) {
  h_prev_ = h_G;
  rate_predicted_ = h_G_rate;
  t_prev_ = t;
  have_prediction_ = true;
}

void ExternalWrenchObserver::update(double t, const Vector6d& h_G, bool trusted) {
  if (!settings_.enabled || !have_prediction_) return;
  const double dt = t - t_prev_;
  have_prediction_ = false;
  if (!trusted || dt <= 0.0 || dt > 0.05) return;  // a gap: the difference says nothing
  const Vector6d innovation = (h_G - h_prev_) / dt - rate_predicted_;
  if (!innovation.allFinite()) return;
  const double a = std::min(1.0, dt / std::max(settings_.time_constant, 1e-6));
  estimate_ += a * (innovation - estimate_);
  for (int i = 0; i < 3; ++i) {
    estimate_(i) = std::clamp(estimate_(i), -settings_.max_force, settings_.max_force);
    estimate_(3 + i) = std::clamp(estimate_(3 + i), -settings_.max_torque, settings_.max_torque);
  }
}

void ExternalWrenchObserver::reset() {
  estimate_.setZero();
  have_prediction_ = false;
}

}  // namespace stride::wbc
