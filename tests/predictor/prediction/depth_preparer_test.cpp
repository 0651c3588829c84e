// Depth in two halves (prepared, then committed) is the same computation as OnDepth: a stream
// whose images are deferred and committed at once gives the very same cycles; committed
// later, they still enter in order.
#include "contactfusion/prediction/depth_preparer.hpp"

#include <gtest/gtest.h>

#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/validation/runner.hpp"
#include "contactfusion/validation/scenario.hpp"

namespace contactfusion::predictor {
namespace {

std::vector<CycleOutput> Replay(const std::vector<Reading>& readings, int commit_after) {
  PredictionService service(LoadServiceSetup(CONTACTFUSION_SOURCE_DIR "/config/service.yaml"));
  std::vector<CycleOutput> all, taken;
  std::vector<int> due;  // reading index at which each deferred image is committed
  for (std::size_t i = 0; i < readings.size(); ++i) {
    Reading r = readings[i];
    if (r.kind == Reading::Kind::kDepth && commit_after >= 0) {
      r.deferred = true;
      due.push_back(static_cast<int>(i) + commit_after);
    }
    EXPECT_FALSE(Deliver(r, &service)) << i;
    while (!due.empty() && due.front() <= static_cast<int>(i)) {
      EXPECT_FALSE(service.CommitDeferredDepth());
      due.erase(due.begin());
    }
    service.TakeCycles(&taken);
    all.insert(all.end(), taken.begin(), taken.end());
  }
  return all;
}

TEST(DepthPreparerTest, DeferredAndCommittedAtOnceIsOnDepth) {
  const ScenarioConfig scenario = LoadScenario(CONTACTFUSION_SOURCE_DIR "/tests/predictor/validation/data/validation_reduced.yaml");
  const SimulatedRun run = SimulateTouches(scenario, 1, 2, 1);
  ASSERT_EQ(run.touches.size(), 1u);
  std::vector<Reading> readings = run.touches[0].readings;
  int images = 0;
  for (const Reading& r : readings) images += r.kind == Reading::Kind::kDepth;
  ASSERT_GT(images, 10);
  const auto sync = Replay(readings, -1), deferred = Replay(readings, 0), later = Replay(readings, 5);
  ASSERT_EQ(sync.size(), deferred.size());
  std::size_t contacts = 0;
  for (std::size_t c = 0; c < sync.size(); ++c) {
    ASSERT_EQ(sync[c].contacts.size(), deferred[c].contacts.size()) << "cycle " << c;
    for (std::size_t k = 0; k < sync[c].contacts.size(); ++k) {
      EXPECT_EQ(sync[c].contacts[k].contact.centroid_W, deferred[c].contacts[k].contact.centroid_W);
      EXPECT_EQ(sync[c].contacts[k].confidence, deferred[c].contacts[k].confidence);
    }
    contacts += sync[c].contacts.size();
  }
  EXPECT_GT(contacts, 0u);
  EXPECT_EQ(later.size(), sync.size());  // committed five readings later: every cycle still comes
  // A commit with nothing deferred is refused, not a crash.
  PredictionService service(LoadServiceSetup(CONTACTFUSION_SOURCE_DIR "/config/service.yaml"));
  const auto why = service.CommitDeferredDepth();
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kInvalid);
}

}  // namespace
}  // namespace contactfusion::predictor
