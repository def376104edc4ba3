// Between the messages' double[3] arrays and Eigen vectors (the conversions of this library only).
#pragma once

#include <Eigen/Core>
#include <array>

namespace stride::interface::detail {

inline void put(const Eigen::Vector3d& v, std::array<double, 3>& out) {
  out = {v.x(), v.y(), v.z()};
}
inline Eigen::Vector3d get(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace stride::interface::detail
