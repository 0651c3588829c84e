// A full prediction-service cycle at the F/T rate on the built-in robot, in contact: joint
// state (mirror, motion support, finger pose), then the wrench (simulator sampled K = 16,
// force-torque, integrator, condenser, attribution, surprise). Range is excluded (issue 5).
// The shipped configuration (contacts scored and selected: confidence.yaml, min_confidence,
// require_felt) against the same service with the selection off, in the same run, as a ratio.
// Run: ./build/tests/bench/contactfusion_service_bench

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "allocation_counter.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "predictor/prediction/service_in_contact.hpp"

using namespace contactfusion;

namespace {

struct Figures {
  double median_us{0}, p99_us{0};
};

Figures Measure(const char* title, predictor::ServiceSetup setup) {
  predictor::PredictionService service(std::move(setup));
  testing::ServiceInContact scenario(&service);
  constexpr int kStages = 9;
  std::vector<double> total, stage[kStages];
  std::vector<std::uint64_t> allocations, joint_allocations;
  std::vector<predictor::CycleOutput> taken;
  const int warmup = 200, cycles = 2000;
  for (int i = 0; i < warmup + cycles; ++i) {
    const std::uint64_t before = bench::AllocationCount();
    const auto start = std::chrono::steady_clock::now();
    scenario.JointState(i);
    const std::uint64_t after_joints = bench::AllocationCount();
    const predictor::StageTimes js = service.stage_times();
    scenario.Wrench(i);
    if (i >= warmup) joint_allocations.push_back(after_joints - before);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    const std::uint64_t allocs = bench::AllocationCount() - before;
    service.TakeCycles(&taken);  // the same vector every time: its storage is recycled
    if (i < warmup) continue;
    const predictor::StageTimes& w = service.stage_times();
    total.push_back(us);
    allocations.push_back(allocs);
    const double parts[kStages] = {js.joint_state_us, js.motion_us, js.finger_us, w.simulator_us, w.force_torque_us,
                                   js.integrator_us + w.integrator_us, w.condense_us, w.confidence_us, w.attribution_us};
    for (int k = 0; k < kStages; ++k) stage[k].push_back(parts[k]);
  }
  auto pct = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))];
  };
  std::printf("%s: service cycle (built-in robot, in contact, %d cycles): median %.0f us, p99 %.0f us, max %.0f us, %zu contacts in the last cycle\n",
              title, cycles, pct(total, 0.5), pct(total, 0.99), pct(total, 1.0), taken.empty() ? 0 : taken.back().contacts.size());
  const char* labels[kStages] = {"mirror + spheres", "motion support", "finger pose", "simulator (sampled, K=16)",
                                 "force-torque", "integrator", "condense", "confidence + selection",
                                 "attribution + surprise"};
  for (int k = 0; k < kStages; ++k) std::printf("  %-28s median %7.1f us   p99 %7.1f us\n", labels[k], pct(stage[k], 0.5), pct(stage[k], 0.99));
  std::sort(allocations.begin(), allocations.end());
  std::sort(joint_allocations.begin(), joint_allocations.end());
  std::printf("  of which in the joint-state call: median %llu\n",
              static_cast<unsigned long long>(joint_allocations[joint_allocations.size() / 2]));
  std::printf("  heap allocations per cycle: median %llu, max %llu (target 0)\n",
              static_cast<unsigned long long>(allocations[allocations.size() / 2]),
              static_cast<unsigned long long>(allocations.back()));
  return {pct(total, 0.5), pct(total, 0.99)};
}

}  // namespace

int main() {
  const std::string config = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml";
  predictor::ServiceSetup baseline = predictor::LoadServiceSetup(config);
  baseline.config.min_confidence = 0.0;
  baseline.config.require_felt = false;
  baseline.confidence = {};
  const Figures off = Measure("baseline (no selection)", std::move(baseline));
  const Figures on = Measure("shipped (confidence + selection)", predictor::LoadServiceSetup(config));
  std::printf("shipped / baseline: median %.2f, p99 %.2f\n", on.median_us / off.median_us, on.p99_us / off.p99_us);
  return 0;
}
