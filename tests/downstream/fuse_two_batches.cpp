// Two sources see a contact at the same place; the installed library fuses them by Eq. (1)
// and condenses one contact there.
#include <cmath>
#include <cstdio>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"

using namespace contactfusion;

int main() {
  fusion::IntegratorSpec spec;
  fusion::SourceSettings s;
  s.type = fusion::HypothesisType::kRegular;
  s.ttl = std::chrono::milliseconds(100);
  s.silence_timeout = std::chrono::seconds(1);
  spec.sources["a"] = s;
  spec.sources["b"] = s;
  fusion::Integrator integrator(spec);
  fusion::UpdateResult last;
  for (const char* name : {"a", "b"}) {
    fusion::HypothesisBatch batch;
    batch.source = *integrator.FindSource(name);
    batch.stamp = Timestamp(1'000'000);
    batch.type = fusion::HypothesisType::kRegular;
    batch.hypotheses.push_back({Eigen::Vector3d(0.1, 0.2, 0.3), 0.5, std::nullopt});
    last = integrator.Add(batch);
  }
  std::vector<fusion::Contact> contacts;
  fusion::CondenseScratch scratch;
  fusion::Condense(fusion::CondenserSpec{}, integrator.space(), &scratch, &contacts);
  if (!last.cycle || contacts.size() != 1 || std::fabs(contacts[0].peak_likelihood - 0.75) > 1e-12) {
    std::printf("downstream: unexpected result (%zu contacts)\n", contacts.size());
    return 1;
  }
  std::printf("downstream: one contact at (%.3f, %.3f, %.3f), H = %.2f\n", contacts[0].centroid_W.x(),
              contacts[0].centroid_W.y(), contacts[0].centroid_W.z(), contacts[0].peak_likelihood);
  return 0;
}
