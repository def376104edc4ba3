#include "stride/perception/surface_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stride::perception {

namespace {
// fixed maximum sizes: Eigen keeps these on the stack
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 10, 10>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 10, 1>;

int basisCount(FitModel model) {
  switch (model) {
    case FitModel::kPlane:
      return 3;
    case FitModel::kQuadratic:
      return 6;
    case FitModel::kCubic:
      return 10;
  }
  return 3;
}
int degree(FitModel model) {
  return model == FitModel::kPlane ? 1 : model == FitModel::kQuadratic ? 2 : 3;
}

[[noreturn]] void fail(const std::string& field, double value, const std::string& why) {
  throw std::invalid_argument("fit." + field + " = " + std::to_string(value) + ": " + why);
}

void basis(double u, double v, int nb, VecN& phi) {
  phi.resize(nb);
  phi(0) = 1.0;
  phi(1) = u;
  phi(2) = v;
  if (nb > 3) {
    phi(3) = u * u;
    phi(4) = u * v;
    phi(5) = v * v;
  }
  if (nb > 6) {
    phi(6) = u * u * u;
    phi(7) = u * u * v;
    phi(8) = u * v * v;
    phi(9) = v * v * v;
  }
}
}  // namespace

const char* toString(FitModel model) {
  switch (model) {
    case FitModel::kPlane:
      return "plane";
    case FitModel::kQuadratic:
      return "quadratic";
    case FitModel::kCubic:
      return "cubic";
  }
  return "?";
}

FitModel fitModelFromString(const std::string& name) {
  if (name == "plane") return FitModel::kPlane;
  if (name == "quadratic") return FitModel::kQuadratic;
  if (name == "cubic") return FitModel::kCubic;
  throw std::invalid_argument("fit.model = '" + name + "': expected plane, quadratic or cubic");
}

void validate(const SurfaceFitSettings& s) {
  if (!(s.radius >= 0.02 && s.radius <= 0.5)) fail("radius", s.radius, "expected 0.02..0.5 m");
  if (!(s.kernel_sigma >= 0.0 && s.kernel_sigma <= 1.0))
    fail("kernel_sigma", s.kernel_sigma, "expected 0..1 m (0: uniform weights)");
  if (!(s.tukey_c >= 1.0 && s.tukey_c <= 20.0)) fail("tukey_c", s.tukey_c, "expected 1..20");
  if (!(s.sigma_model >= 0.0 && s.sigma_model < 0.1))
    fail("sigma_model", s.sigma_model, "expected 0..0.1 m");
  if (!(s.misfit_at_radius >= 0.0 && s.misfit_at_radius < 0.1))
    fail("misfit_at_radius", s.misfit_at_radius, "expected 0..0.1 m");
  if (!(s.iterations >= 1 && s.iterations <= 50))
    fail("iterations", s.iterations, "expected 1..50");
  if (!(s.min_support_plane >= 3)) fail("min_support_plane", s.min_support_plane, "expected >= 3");
  if (!(s.min_support_curved >= 10 && s.min_support_curved >= s.min_support_plane))
    fail("min_support_curved", s.min_support_curved, "expected >= 10 and >= fit.min_support_plane");
  if (!(s.slope_prior > 0.0)) fail("slope_prior", s.slope_prior, "expected > 0");
  if (!(s.curvature_prior > 0.0)) fail("curvature_prior", s.curvature_prior, "expected > 0");
  if (!(s.cubic_prior > 0.0)) fail("cubic_prior", s.cubic_prior, "expected > 0");
}

int SurfaceFitter::capacityFor(double radius, double resolution) {
  const int side = static_cast<int>(std::ceil(2.0 * radius / resolution)) + 2;
  return side * side;
}

SurfaceFitter::SurfaceFitter(const SurfaceFitSettings& settings, int capacity)
    : settings_(settings), capacity_(capacity) {
  validate(settings_);
  if (capacity_ < 1) throw std::invalid_argument("SurfaceFitter: capacity must be >= 1");
  const auto n = static_cast<std::size_t>(capacity_);
  samples_.resize(n);
  kernel_.resize(capacity_);
  sigma2_.resize(capacity_);
  weight_.resize(capacity_);
  residual_.resize(capacity_);
  scratch_.resize(capacity_);
  inlier_.resize(n);
}

bool SurfaceFitter::add(const SurfaceSample& sample) {
  if (count_ >= capacity_) return false;
  samples_[static_cast<std::size_t>(count_++)] = sample;
  return true;
}

SurfaceFit SurfaceFitter::fit(double cx, double cy) { return fit(cx, cy, settings_.model); }

SurfaceFit SurfaceFitter::fit(double cx, double cy, FitModel model) {
  SurfaceFit out;
  const int n = count_;
  const SurfaceFitSettings& s = settings_;
  if (n < s.min_support_plane) {
    out.outliers = 0;
    out.support = n;
    return out;
  }
  const double r = s.radius, inv_r = 1.0 / r;

  // per-sample kernel weight and σ_i² (cell variance, model floor, misfit growing with distance)
  auto misfitVariance = [&](FitModel m, double d) {
    const double e = s.misfit_at_radius * std::pow(d * inv_r, degree(m) + 1);
    return e * e;
  };
  for (int i = 0; i < n; ++i) {
    const SurfaceSample& p = samples_[static_cast<std::size_t>(i)];
    const double dx = p.x - cx, dy = p.y - cy, d2 = dx * dx + dy * dy;
    kernel_(i) =
        s.kernel_sigma > 0.0 ? std::exp(-d2 / (2.0 * s.kernel_sigma * s.kernel_sigma)) : 1.0;
    sigma2_(i) = p.variance + s.sigma_model * s.sigma_model + misfitVariance(model, std::sqrt(d2));
    weight_(i) = kernel_(i) / sigma2_(i);
    inlier_[static_cast<std::size_t>(i)] = 1;
  }
  const double min_sigma = std::sqrt(sigma2_.head(n).minCoeff());

  int nb = basisCount(model);
  // the prior precision of each coefficient (θ_0 has none), in the scaled coordinates u = dx / r
  auto priorPrecision = [&](int j) {
    if (j == 0) return 0.0;
    double sd = 0.0;
    if (j <= 2)
      sd = s.slope_prior * r;
    else if (j <= 5)
      sd = s.curvature_prior * r * r;
    else
      sd = s.cubic_prior * r * r * r;
    return 1.0 / (sd * sd);
  };

  MatN A(nb, nb);
  VecN b(nb), theta(nb), phi(nb);
  auto solve = [&]() {
    A.setZero(nb, nb);
    b.setZero(nb);
    for (int i = 0; i < n; ++i) {
      const double w = weight_(i);
      if (w <= 0.0) continue;
      const SurfaceSample& p = samples_[static_cast<std::size_t>(i)];
      basis((p.x - cx) * inv_r, (p.y - cy) * inv_r, nb, phi);
      A.noalias() += w * phi * phi.transpose();
      b.noalias() += w * p.z * phi;
    }
    for (int j = 0; j < nb; ++j) A(j, j) += priorPrecision(j);
    Eigen::LDLT<MatN> ldlt(A);
    if (ldlt.info() != Eigen::Success) return false;
    theta = ldlt.solve(b);
    return theta.allFinite();
  };
  auto residuals = [&]() {
    for (int i = 0; i < n; ++i) {
      const SurfaceSample& p = samples_[static_cast<std::size_t>(i)];
      basis((p.x - cx) * inv_r, (p.y - cy) * inv_r, nb, phi);
      residual_(i) = p.z - phi.dot(theta);
    }
  };

  int inliers = n;
  double scale = 0.0;  // the robust scale: 1.4826 MAD of the first pass, halved every pass
  for (int it = 0; it < s.iterations; ++it) {
    if (!solve()) return out;
    residuals();
    if (it == 0) {
      for (int i = 0; i < n; ++i) scratch_(i) = std::abs(residual_(i));
      double* first = scratch_.data();
      std::nth_element(first, first + n / 2, first + n);
      scale = 1.4826 * first[n / 2];
    } else {
      scale *= 0.5;
    }
    const bool final_bound = scale <= min_sigma;
    int count = 0;
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const double sigma = std::sqrt(sigma2_(i));
      const double bound = s.tukey_c * std::max(sigma, scale);
      const double u = residual_(i) / bound;
      const double rho = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
      weight_(i) = kernel_(i) * rho / sigma2_(i);
      const char in = rho > 0.0 ? 1 : 0;
      changed = changed || in != inlier_[static_cast<std::size_t>(i)];
      inlier_[static_cast<std::size_t>(i)] = in;
      count += in;
    }
    inliers = count;
    if (inliers < s.min_support_plane) {
      out.support = inliers;
      out.outliers = n - inliers;
      return out;
    }
    if (model != FitModel::kPlane && inliers < s.min_support_curved) {
      model = FitModel::kPlane;  // too little left for curvature: the plane, with its own σ_i
      nb = basisCount(model);
      A.resize(nb, nb);
      b.resize(nb);
      theta.resize(nb);
      for (int i = 0; i < n; ++i) {
        const SurfaceSample& p = samples_[static_cast<std::size_t>(i)];
        const double dx = p.x - cx, dy = p.y - cy;
        const double rho_w = weight_(i) * sigma2_(i);  // kernel · ρ
        sigma2_(i) = p.variance + s.sigma_model * s.sigma_model +
                     misfitVariance(model, std::sqrt(dx * dx + dy * dy));
        weight_(i) = rho_w / sigma2_(i);
      }
      changed = true;
    }
    if (final_bound && !changed) break;
  }
  if (!solve()) return out;
  residuals();

  // covariance of θ: the sandwich A⁻¹ (Σ w_i² σ_i² φφᵀ) A⁻¹, scaled up when the residuals are
  // larger than the σ_i claim
  MatN B = MatN::Zero(nb, nb);
  double chi2 = 0.0, sum_r2 = 0.0;
  std::int64_t oldest = std::numeric_limits<std::int64_t>::max(),
               newest = std::numeric_limits<std::int64_t>::min();
  for (int i = 0; i < n; ++i) {
    if (!inlier_[static_cast<std::size_t>(i)]) continue;
    const SurfaceSample& p = samples_[static_cast<std::size_t>(i)];
    basis((p.x - cx) * inv_r, (p.y - cy) * inv_r, nb, phi);
    const double w = weight_(i);
    B.noalias() += (w * w * sigma2_(i)) * phi * phi.transpose();
    chi2 += residual_(i) * residual_(i) / sigma2_(i);
    sum_r2 += residual_(i) * residual_(i);
    oldest = std::min(oldest, p.stamp_ns);
    newest = std::max(newest, p.stamp_ns);
  }
  Eigen::LDLT<MatN> ldlt(A);
  const MatN Ainv = ldlt.solve(MatN::Identity(nb, nb));
  const double dof = std::max(1, inliers - nb);
  const MatN cov = Ainv * B * Ainv * std::max(1.0, chi2 / dof);

  out.valid = true;
  out.model = model;
  out.height = theta(0);
  out.gradient = Eigen::Vector2d(theta(1), theta(2)) * inv_r;
  const Eigen::Vector3d m(-out.gradient.x(), -out.gradient.y(), 1.0);
  out.normal = m.normalized();
  out.offset = out.normal.dot(Eigen::Vector3d(cx, cy, out.height));
  out.rms = std::sqrt(sum_r2 / inliers);
  out.support = inliers;
  out.outliers = n - inliers;
  // normal direction error: J = ∂n/∂g = (I − n nᵀ) / ‖m‖ · ∂m/∂g
  Eigen::Matrix<double, 3, 2> dm_dg = Eigen::Matrix<double, 3, 2>::Zero();
  dm_dg(0, 0) = -1.0;
  dm_dg(1, 1) = -1.0;
  const Eigen::Matrix<double, 3, 2> J =
      (Eigen::Matrix3d::Identity() - out.normal * out.normal.transpose()) / m.norm() * dm_dg;
  const Eigen::Matrix2d cov_g = cov.block(1, 1, 2, 2) * (inv_r * inv_r);
  out.normal_std = std::sqrt(std::max(0.0, (J * cov_g * J.transpose()).trace()));
  out.oldest_ns = oldest;
  out.newest_ns = newest;
  return out;
}

}  // namespace stride::perception
