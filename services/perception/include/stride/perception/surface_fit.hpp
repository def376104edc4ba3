// The plane of one foothold region, for the paper's eq. (terrain_plane) A_P (c + δc) = b_P.
//
// A local polynomial surface z = θᵀ φ(u, v) is fitted to the map samples around the foothold
// (u, v) = ((x − c_x) / r, (y − c_y) / r), and the plane is its tangent at the foothold:
//   height  z_0 = θ_0,   gradient g = (θ_1, θ_2) / r,   A_P = (−g_x, −g_y, 1) / ‖·‖,
//   b_P = A_P · (c_x, c_y, z_0).
// Models (φ): plane [1 u v]; quadratic [… u² uv v²]; cubic [… u³ u²v uv² v³].
// Why not a plane: a plane over a foot-sized patch of a λ = 0.6 m wave underestimates the slope
// and sits 1–2 cm above troughs and below crests; the quadratic removes the height bias (the
// curvature is in the model), and a Gaussian distance weight on the samples (kernel_sigma)
// shrinks the slope bias that the cubic part of the surface leaves (docs/perception.md has the
// numbers for each model).
//
// Weighted least squares with a weak Gaussian prior on every coefficient but θ_0 (a ridge:
// slope_prior, curvature_prior, cubic_prior are the prior standard deviations of the gradient,
// of the second and of the third derivative terms), so that a region seen along lines only (the
// scanner's rows) still has a unique answer that leans towards flat, not a wild one.
//   minimize Σ_i w_i (z_i − θᵀφ_i)² + Σ_j θ_j² / s_j²,   w_i = k_i ρ_i / σ_i²
// with σ_i² = the cell's variance + sigma_model² + (misfit_at_radius (d_i / r)^(degree+1))² (the
// last term: the model's truncation error grows with the distance from the foothold),
// k_i = exp(−d_i² / 2 kernel_sigma²) and ρ_i the Tukey biweight of the residual: robust iteratively
// reweighted least squares (Huber, "Robust Statistics", ch. 7). The Tukey bound is tukey_c ·
// max(σ_i, 1.4826 MAD) in the first iteration and shrinks to tukey_c · σ_i, so the fit first finds
// the dominant surface near the foothold and then rejects what does not lie on it (the next block
// of a rough patch, a wrong cell). Samples with ρ_i = 0 at the end are outliers.
//
// Falls back to the plane model when fewer than min_support_curved samples remain, and reports no
// plane below min_support_plane. Nothing allocates after construction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace stride::perception {

enum class FitModel : std::uint8_t { kPlane, kQuadratic, kCubic };
const char* toString(FitModel model);
/// "plane" | "quadratic" | "cubic"; throws std::invalid_argument otherwise.
FitModel fitModelFromString(const std::string& name);

struct SurfaceFitSettings {
  FitModel model{FitModel::kQuadratic};
  double radius{0.10};             // m, region radius (samples within it are used)
  double kernel_sigma{0.05};       // m, Gaussian distance weight; 0: uniform
  double tukey_c{4.5};             // inlier bound in units of σ_i
  double sigma_model{0.001};       // m, added to each sample's σ: surface the model cannot follow
  double misfit_at_radius{0.004};  // m, and this much more at the region's edge, growing as
                                   // (d / r)^(degree + 1): the model's truncation error
  int iterations{10};              // robust reweighting passes (at most)
  int min_support_curved{12};      // fewer inliers: plane model
  int min_support_plane{4};        // fewer inliers: no plane
  double slope_prior{2.0};         // prior std of the gradient (dimensionless)
  double curvature_prior{20.0};    // prior std of the second-derivative coefficients, 1/m
  double cubic_prior{200.0};       // prior std of the third-derivative coefficients, 1/m²
};

/// Throws std::invalid_argument naming the field and value.
void validate(const SurfaceFitSettings& settings);

/// One sample of the region (a map cell), in world coordinates.
struct SurfaceSample {
  double x{0.0}, y{0.0}, z{0.0};  // m, W
  double variance{0.0};           // m², the map's σ² of it
  std::int64_t stamp_ns{0};       // sim time of its newest measurement
};

struct SurfaceFit {
  bool valid{false};
  FitModel model{FitModel::kPlane};  // the model that produced it (after any fallback)
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};  // A_P, unit, z > 0
  double offset{0.0};                                // b_P
  double height{0.0};                                // z_0, the surface at the foothold
  Eigen::Vector2d gradient{Eigen::Vector2d::Zero()};
  double rms{0.0};                          // RMS residual over the inliers, m
  int support{0};                           // inliers
  int outliers{0};                          // samples rejected
  double normal_std{0.0};                   // rad, 1σ of the normal's direction
  std::int64_t oldest_ns{0}, newest_ns{0};  // stamps of the inliers
};

class SurfaceFitter {
 public:
  /// capacity: the most samples one region can hold (see capacityFor).
  SurfaceFitter(const SurfaceFitSettings& settings, int capacity);

  /// Samples a region of `radius` can hold on a map of cells of side `resolution`.
  static int capacityFor(double radius, double resolution);

  const SurfaceFitSettings& settings() const { return settings_; }
  void clear() { count_ = 0; }
  /// False (and dropped) when full.
  bool add(const SurfaceSample& sample);
  int count() const { return count_; }

  /// Fits around (cx, cy) with the settings' model. Not allocating.
  SurfaceFit fit(double cx, double cy);
  /// The same with another model (for comparisons).
  SurfaceFit fit(double cx, double cy, FitModel model);

 private:
  SurfaceFitSettings settings_;
  int capacity_{0}, count_{0};
  std::vector<SurfaceSample> samples_;
  Eigen::VectorXd kernel_, sigma2_, weight_, residual_, scratch_;
  std::vector<char> inlier_;
};

}  // namespace stride::perception
