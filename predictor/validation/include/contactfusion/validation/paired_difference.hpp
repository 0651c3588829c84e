#pragma once
/// @file
/// How sure a comparison of two estimates on the same cases is: the paired differences' mean
/// with its 95 % interval (Student's t), their median and their signs. "Refinement is at least
/// as good" on 15 objects or 66 touches is a statement about that interval, not about the sign
/// of one mean: where it holds 0, the run cannot tell the two apart.

#include <vector>

namespace contactfusion::predictor {

struct PairedDifference {
  int n{0};                 ///< pairs (finite differences only)
  double mean{0};           ///< of b − a over the pairs
  double half_width_95{0};  ///< t(0.975, n − 1) · sd / √n; infinite for fewer than 2 pairs
  double median{0};
  int lower{0}, higher{0};  ///< pairs with b below, above a (ties neither)
};

/// The differences b − a, each one a pair of the same case (non-finite ones are left out).
PairedDifference SummarizePairedDifferences(const std::vector<double>& b_minus_a);

/// The two-sided 95 % quantile of Student's t with `dof` ≥ 1 degrees of freedom (exact for 1
/// and 2, the Cornish–Fisher expansion to 1/ν⁴ above: within 0.004 from ν = 3).
double StudentT975(int dof);

}  // namespace contactfusion::predictor
