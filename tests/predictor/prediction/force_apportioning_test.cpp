#include "contactfusion/prediction/force_apportioning.hpp"

#include <gtest/gtest.h>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"

namespace contactfusion::predictor {
namespace {

// One 4 N push seen by a single-contact F/T source whose likelihood lies 3:1 at two places:
// fusion gives each contact the whole 4 N; apportioned, they get 3 N and 1 N, summing to 4 N.
TEST(ForceApportioningTest, ContactsExplainingOneWrenchSumToIt) {
  fusion::IntegratorSpec spec;
  fusion::SourceSettings ft;
  ft.type = fusion::HypothesisType::kRegular;
  ft.single_contact = true;
  spec.sources["ft"] = ft;
  fusion::Integrator in(spec);
  fusion::HypothesisBatch b;
  b.source = *in.FindSource("ft");
  b.stamp = Timestamp(1'000'000);
  const Eigen::Vector3d f(0, 0, -4);
  for (int i = 0; i < 3; ++i) b.hypotheses.push_back({Eigen::Vector3d(0.0025 + 0.005 * i, 0.0025, 0.0025), 0.25, f});
  b.hypotheses.push_back({Eigen::Vector3d(0.2025, 0.0025, 0.0025), 0.25, f});
  ASSERT_TRUE(in.Add(b).cycle);
  fusion::CondenserSpec cond;
  cond.t_low = 0.1;
  std::vector<fusion::Contact> contacts;
  fusion::CondenseScratch cs;
  fusion::Condense(cond, in.space(), &cs, &contacts);
  ASSERT_EQ(contacts.size(), 2u);
  std::vector<AttributedContact> attributed(2);
  for (int i = 0; i < 2; ++i) {
    attributed[i].contact = contacts[i];
    ASSERT_TRUE(contacts[i].f_W);
    EXPECT_TRUE(contacts[i].f_W->isApprox(f, 1e-6));  // the fusion's mean: the whole force each
  }
  ForceScratch scratch;
  ApportionForces(in.space(), &attributed, &scratch);
  ASSERT_TRUE(attributed[0].force_W && attributed[1].force_W);
  EXPECT_TRUE((*attributed[0].force_W + *attributed[1].force_W).isApprox(f, 1e-6));
  const double big = std::max(attributed[0].force_W->norm(), attributed[1].force_W->norm());
  EXPECT_NEAR(big, 3.0, 1e-5);  // 3 of the 4 voxels' likelihood
  // A contact no force-measuring source reached has no force.
  attributed[1].contact.voxels.clear();
  ApportionForces(in.space(), &attributed, &scratch);
  EXPECT_FALSE(attributed[1].force_W);
  EXPECT_TRUE(attributed[0].force_W->isApprox(f, 1e-6));
}

}  // namespace
}  // namespace contactfusion::predictor
