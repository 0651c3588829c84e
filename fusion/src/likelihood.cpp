#include "contactfusion/fusion/likelihood.hpp"

#include <algorithm>
#include <cmath>

namespace contactfusion::fusion {

bool NormaliseSingleContact(std::vector<double>* p) {
  double sum = 0.0;
  for (double v : *p) sum += v;
  if (!(std::isfinite(sum) && sum > 0.0)) return false;
  for (double& v : *p) v /= sum;
  return true;
}

double BinaryLikelihood(double weight) { return std::clamp(weight, 0.0, 1.0); }

double ValueLikelihood(double value, double max_value, double full_scale_reference) {
  const double denominator = std::max(max_value, full_scale_reference);
  if (!(denominator > 0.0)) return 0.0;
  return std::clamp(value / denominator, 0.0, 1.0);
}

double DistanceLikelihood(double distance, double lambda) {
  const double l2 = lambda * lambda;
  return l2 / (l2 + distance * distance);
}

}  // namespace contactfusion::fusion
