#include "stride/plant/height_scanner.hpp"

#include <cmath>
#include <stdexcept>

#include "stride/math/rotation.hpp"

namespace stride::plant {
namespace {
int gridCount(double span, double step) {
  return static_cast<int>(std::floor(span / step + 1e-9)) + 1;
}
}  // namespace

HeightScanner::HeightScanner(const HeightScanSettings& settings)
    : settings_(settings), rng_state_(settings.seed) {
  foot_n_ = gridCount(2.0 * settings_.foot_half_size, settings_.foot_step);
  ahead_nx_ = gridCount(settings_.ahead_x_max - settings_.ahead_x_min, settings_.ahead_step);
  ahead_ny_ = gridCount(settings_.ahead_y_max - settings_.ahead_y_min, settings_.ahead_step);
  samples_per_scan_ = 2 * foot_n_ * foot_n_ + ahead_nx_ * ahead_ny_;
  if (samples_per_scan_ > kMaxHeightSamples)
    throw std::invalid_argument("height_scan: the grids need " + std::to_string(samples_per_scan_) +
                                " rays, more than the message's " +
                                std::to_string(kMaxHeightSamples));
}

// splitmix64 as the generator: portable and reproducible across standard libraries
double HeightScanner::uniform() {
  uint64_t z = (rng_state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double HeightScanner::gaussian() {
  // Box-Muller; one value per call keeps the stream simple
  const double u1 = uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void HeightScanner::castAt(const Plant& plant, double x, double y, double z_top) {
  const int k = data_.sample_count++;
  const auto hit =
      plant.castRay({x, y, z_top}, {0.0, 0.0, -1.0}, 2.0 * settings_.sensor_height + 2.0);
  const bool dropped = uniform() < settings_.dropout;
  const double noise = settings_.noise_std > 0.0 ? settings_.noise_std * gaussian() : 0.0;
  data_.valid[static_cast<size_t>(k)] = hit.has_value() && !dropped;
  data_.position[static_cast<size_t>(k)] =
      hit ? Eigen::Vector3d(x, y, hit->point.z() + noise) : Eigen::Vector3d(x, y, 0.0);
}

const HeightScanData& HeightScanner::scan(const Plant& plant) {
  const PlantState& s = plant.state();
  const Eigen::Vector3d p_WB = s.q.head<3>();
  const Eigen::Quaterniond quat(s.q(3), s.q(4), s.q(5), s.q(6));
  const double yaw = math::quaternionToRpy(quat).z();
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const double z_top = p_WB.z() + settings_.sensor_height;
  data_.sim_time = s.time;
  data_.sensor_position = Eigen::Vector3d(p_WB.x(), p_WB.y(), z_top);
  data_.sample_count = 0;

  // around each foot: the foot bodies' CoM is a stable centre in x, y
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector3d centre = plant.bodyComWorld(plant.model().foot(f).body);
    for (int i = 0; i < foot_n_; ++i)
      for (int j = 0; j < foot_n_; ++j) {
        const double dx = -settings_.foot_half_size + i * settings_.foot_step;
        const double dy = -settings_.foot_half_size + j * settings_.foot_step;
        castAt(plant, centre.x() + c * dx - sn * dy, centre.y() + sn * dx + c * dy, z_top);
      }
  }
  // ahead of the torso, in the heading frame
  for (int i = 0; i < ahead_nx_; ++i)
    for (int j = 0; j < ahead_ny_; ++j) {
      const double dx = settings_.ahead_x_min + i * settings_.ahead_step;
      const double dy = settings_.ahead_y_min + j * settings_.ahead_step;
      castAt(plant, p_WB.x() + c * dx - sn * dy, p_WB.y() + sn * dx + c * dy, z_top);
    }
  return data_;
}

}  // namespace stride::plant
