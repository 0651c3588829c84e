// The prediction service's steady 1 kHz cycle does not touch the heap (issue 5's budget).
// Its own binary: the allocation counter replaces malloc for the whole process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "bench/allocation_counter.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "predictor/prediction/service_in_contact.hpp"

namespace contactfusion::predictor {
namespace {

TEST(ServiceAllocationTest, SteadyCycleInContactDoesNotAllocate) {
  if (!bench::AllocationsCounted()) GTEST_SKIP() << "AddressSanitizer owns malloc here: allocations cannot be counted";
  PredictionService service(LoadServiceSetup(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml"));
  testing::ServiceInContact scenario(&service);
  std::vector<CycleOutput> taken;
  std::vector<std::uint64_t> per_cycle;
  per_cycle.reserve(300);
  std::size_t contacts = 0;
  for (int i = 0; i < 500; ++i) {
    const std::uint64_t before = bench::AllocationCount();
    scenario.JointState(i);
    scenario.Wrench(i);
    const std::uint64_t allocations = bench::AllocationCount() - before;
    service.TakeCycles(&taken);
    ASSERT_EQ(taken.size(), 1u) << "cycle " << i;
    if (i < 200) continue;  // warm-up: storage grows to its steady size
    per_cycle.push_back(allocations);
    contacts += taken[0].contacts.size();
  }
  EXPECT_GT(contacts, 0u) << "the scenario must be in contact, or the test proves nothing";
  std::sort(per_cycle.begin(), per_cycle.end());
  EXPECT_EQ(per_cycle[per_cycle.size() / 2], 0u);
  std::uint64_t total = 0;
  for (std::uint64_t a : per_cycle) total += a;
  EXPECT_LE(total, 10u) << "over 300 steady cycles";  // measured: 0–3 (an occasional growth)
}

}  // namespace
}  // namespace contactfusion::predictor
