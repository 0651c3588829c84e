#include "contactfusion/validation/paired_difference.hpp"

#include <cmath>
#include <limits>

#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor {

double StudentT975(int dof) {
  if (dof <= 0) return std::numeric_limits<double>::infinity();
  if (dof == 1) return 12.7062047;
  if (dof == 2) return 4.30265273;
  const double z = 1.959963984540054, z2 = z * z, v = dof;
  const double g1 = (z2 + 1) * z / 4;
  const double g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
  const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
  const double g4 = ((((79 * z2 + 776) * z2 + 1482) * z2 - 1920) * z2 - 945) * z / 92160;
  return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}

PairedDifference SummarizePairedDifferences(const std::vector<double>& b_minus_a) {
  PairedDifference d;
  std::vector<double> kept;
  for (double x : b_minus_a)
    if (std::isfinite(x)) kept.push_back(x);
  d.n = static_cast<int>(kept.size());
  if (d.n == 0) {
    d.half_width_95 = std::numeric_limits<double>::infinity();
    return d;
  }
  double sum = 0;
  for (double x : kept) {
    sum += x;
    d.lower += x < 0 ? 1 : 0;
    d.higher += x > 0 ? 1 : 0;
  }
  d.mean = sum / d.n;
  double ss = 0;
  for (double x : kept) ss += (x - d.mean) * (x - d.mean);
  d.half_width_95 = d.n < 2 ? std::numeric_limits<double>::infinity() : StudentT975(d.n - 1) * std::sqrt(ss / (d.n - 1) / d.n);
  d.median = Median(kept);
  return d;
}

}  // namespace contactfusion::predictor
