#include "pdmls/fit/curve_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "pdmls/core/error.hpp"

namespace pdmls {

int local_extrema(const Eigen::VectorXd& y, double flat) {
  require(std::isfinite(flat) && flat >= 0.0, "local_extrema: flat must be a finite number >= 0, got {}", flat);
  int count = 0, last_sign = 0;
  for (Eigen::Index k = 0; k + 1 < y.size(); ++k) {
    const double d = y[k + 1] - y[k];
    if (std::abs(d) <= flat) continue;
    const int sign = d > 0.0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) ++count;
    last_sign = sign;
  }
  return count;
}

int spurious_extrema(const Eigen::VectorXd& fit, const Eigen::VectorXd& truth) {
  require(fit.size() == truth.size(), "spurious_extrema: {} fitted samples for {} true ones", fit.size(),
          truth.size());
  if (fit.size() == 0) return 0;
  const double flat = 1e-12 * std::max(fit.cwiseAbs().maxCoeff(), truth.cwiseAbs().maxCoeff());
  return local_extrema(fit, flat) - local_extrema(truth, flat);
}

double max_jump(const Eigen::VectorXd& fit, const Eigen::VectorXd& truth) {
  require(fit.size() == truth.size(), "max_jump: {} fitted samples for {} true ones", fit.size(), truth.size());
  const Eigen::Index n = fit.size();
  if (n < 4) return 0.0;
  const Eigen::VectorXd e = fit - truth;
  const Eigen::VectorXd d = e.tail(n - 1) - e.head(n - 1);  // D_k, k = 0..n-2
  double jump = 0.0;
  for (Eigen::Index k = 1; k + 1 < d.size(); ++k) jump = std::max(jump, std::abs(d[k] - 0.5 * (d[k - 1] + d[k + 1])));
  return jump;
}

}  // namespace pdmls
