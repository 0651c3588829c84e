#include "contactfusion/validation/confidence_fit.hpp"

#include <Eigen/Dense>

#include <cmath>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {

ConfidenceConfig FitConfidence(const std::vector<ConfidenceSample>& samples, double l2) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  constexpr auto k = static_cast<Eigen::Index>(kConfidenceFeatures);
  int real = 0;
  for (const ConfidenceSample& s : samples) real += s.real ? 1 : 0;
  CF_THROW_UNLESS(n > 0 && real > 0 && real < n, "confidence fit: got ", n, " contacts of which ", real,
                  " real, expected both real and spurious ones");
  // Standardised design matrix with an intercept column.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(k), sd = Eigen::VectorXd::Zero(k);
  for (const ConfidenceSample& s : samples)
    for (Eigen::Index j = 0; j < k; ++j) mean[j] += s.features[static_cast<std::size_t>(j)];
  mean /= static_cast<double>(n);
  for (const ConfidenceSample& s : samples)
    for (Eigen::Index j = 0; j < k; ++j) sd[j] += std::pow(s.features[static_cast<std::size_t>(j)] - mean[j], 2);
  for (Eigen::Index j = 0; j < k; ++j) sd[j] = sd[j] > 0 ? std::sqrt(sd[j] / static_cast<double>(n)) : 1.0;
  Eigen::MatrixXd X(n, k + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ConfidenceSample& s = samples[static_cast<std::size_t>(i)];
    X(i, 0) = 1.0;
    for (Eigen::Index j = 0; j < k; ++j) X(i, j + 1) = (s.features[static_cast<std::size_t>(j)] - mean[j]) / sd[j];
    y[i] = s.real ? 1.0 : 0.0;
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(k + 1);
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(k + 1, l2);
  penalty[0] = 0.0;  // the intercept is not shrunk
  auto objective = [&](const Eigen::VectorXd& b) {
    const Eigen::VectorXd z = X * b;
    double log_likelihood = 0;
    for (Eigen::Index i = 0; i < n; ++i)  // log σ(z) for y = 1, log(1 − σ(z)) for y = 0, stably
      log_likelihood -= y[i] > 0.5 ? std::log1p(std::exp(-z[i])) : std::log1p(std::exp(z[i]));
    return log_likelihood - 0.5 * (penalty.array() * b.array().square()).sum();
  };
  double current = objective(beta);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd z = X * beta;
    const Eigen::VectorXd p = (1.0 + (-z.array()).exp()).inverse().matrix();
    const Eigen::VectorXd gradient = X.transpose() * (y - p) - (penalty.array() * beta.array()).matrix();
    const Eigen::VectorXd w = (p.array() * (1.0 - p.array())).matrix();
    Eigen::MatrixXd hessian = X.transpose() * w.asDiagonal() * X;
    hessian.diagonal() += penalty;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    double t = 1.0, next = objective(beta + step);
    while (next < current && t > 1e-6) {  // backtrack until the posterior improves
      t *= 0.5;
      next = objective(beta + t * step);
    }
    if (next < current) break;
    beta += t * step;
    const bool converged = next - current < 1e-10 * (1.0 + std::abs(current));
    current = next;
    if (converged) break;
  }
  // Back to the raw features: w_j = β_j / sd_j, bias = β_0 − Σ β_j mean_j / sd_j.
  ConfidenceConfig out;
  out.bias = beta[0];
  for (Eigen::Index j = 0; j < k; ++j) {
    out.weights.w[static_cast<std::size_t>(j)] = beta[j + 1] / sd[j];
    out.bias -= beta[j + 1] * mean[j] / sd[j];
  }
  return out;
}

}  // namespace contactfusion::predictor
