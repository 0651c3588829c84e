// Benchmarks of the fusion core against OctoMap's OcTree::updateNode on the same input
// (paper-scale loads). Run: ./build/tests/bench/contactfusion_bench
// The summary at the end prints the ratios the README quotes.

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"

#include "allocation_counter.hpp"
#include "bench_summary.hpp"

namespace contactfusion::fusion {
namespace {

constexpr int kSources = 5;
constexpr int kPerCycle = 10000;
constexpr int kCycleNs = 1000000;  // 1 kHz
constexpr int kDistinctCycles = 64;

// Pre-drawn input: kDistinctCycles cycles of kSources batches each.
struct Workload {
  std::vector<std::vector<std::vector<Hypothesis>>> cycles;  // [cycle][source] -> hypotheses
};

Workload MakeBlobs() {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.01);  // σ = 1 cm
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d centres[3] = {{0.40, 0.10, 0.80}, {0.45, 0.05, 0.82}, {0.38, 0.15, 0.78}};
  Workload w;
  w.cycles.resize(kDistinctCycles);
  for (auto& cycle : w.cycles) {
    cycle.resize(kSources);
    for (auto& batch : cycle) {
      for (int i = 0; i < kPerCycle / kSources; ++i) {
        const Eigen::Vector3d& c = centres[i % 3];
        batch.push_back({c + Eigen::Vector3d(n(rng), n(rng), n(rng)), 0.05 + 0.5 * u(rng),
                         Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), -4.0)});
      }
    }
  }
  return w;
}

Workload MakeCube() {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 0.3);  // a uniform 30 cm cube
  Workload w;
  w.cycles.resize(kDistinctCycles);
  for (auto& cycle : w.cycles) {
    cycle.resize(kSources);
    for (auto& batch : cycle)
      for (int i = 0; i < kPerCycle / kSources; ++i)
        batch.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.3, Eigen::Vector3d(0, 0, -4.0)});
  }
  return w;
}

const Workload& Blobs() {
  static const Workload w = MakeBlobs();
  return w;
}
const Workload& Cube() {
  static const Workload w = MakeCube();
  return w;
}

using bench::CycleTimes;

void FuseWorkload(benchmark::State& state, const Workload& w, Retention retention) {
  IntegratorSpec spec;
  std::vector<SourceId> ids;
  for (int s = 0; s < kSources; ++s) {
    SourceSettings settings;
    settings.type = HypothesisType::kRegular;
    settings.ttl = Duration(10 * kCycleNs);  // ttl = 10 cycles
    settings.silence_timeout = Duration(5 * kCycleNs);
    settings.retention = retention;
    spec.sources["s" + std::to_string(s)] = settings;
  }
  Integrator integrator(spec);
  for (int s = 0; s < kSources; ++s) ids.push_back(*integrator.FindSource("s" + std::to_string(s)));
  // Batches built once per distinct cycle, as a generator would leave them; only the stamps
  // change, so the timed region reads the input once, like the real loop.
  std::vector<std::vector<HypothesisBatch>> prepared(w.cycles.size(), std::vector<HypothesisBatch>(kSources));
  for (std::size_t c = 0; c < w.cycles.size(); ++c)
    for (int s = 0; s < kSources; ++s) {
      prepared[c][s].source = ids[s];
      prepared[c][s].type = HypothesisType::kRegular;
      prepared[c][s].hypotheses = w.cycles[c][s];
    }
  std::vector<HypothesisBatch>* batches_ptr = nullptr;
  std::int64_t t = 0;
  std::size_t cycle = 0;
  auto run_cycle = [&] {
    batches_ptr = &prepared[cycle++ % prepared.size()];
    t += kCycleNs;
    for (auto& b : *batches_ptr) b.stamp = Timestamp(t);
  };
  for (int i = 0; i < 40; ++i) {  // warm-up to steady state
    run_cycle();
    for (auto& b : *batches_ptr) integrator.Add(b);
  }
  CycleTimes times;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    run_cycle();
    const std::uint64_t before = contactfusion::bench::AllocationCount();
    const auto start = std::chrono::steady_clock::now();
    UpdateResult last;
    for (auto& b : *batches_ptr) last = integrator.Add(b);
    const auto stop = std::chrono::steady_clock::now();
    allocations += contactfusion::bench::AllocationCount() - before;
    if (!last.cycle) state.SkipWithError("no cycle fired");
    times.us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }
  times.Report(state);
  state.counters["allocs_per_cycle"] = static_cast<double>(allocations) / static_cast<double>(state.iterations());
  state.counters["voxels"] = static_cast<double>(integrator.space().size());
}

// `saturating`: OctoMap's default clamping, under which a voxel hit ~5 times stops changing
// and updateNode returns after a search (fusion/README.md "Pitfalls"). Otherwise the clamping thresholds
// and hit probability are set so no voxel saturates and every call is a real update.
void OcTreeWorkload(benchmark::State& state, const Workload& w, bool saturating) {
  octomap::OcTree tree(0.005);
  if (!saturating) {
    tree.setProbHit(0.5001);
    tree.setClampingThresMax(0.999999);
  }
  std::size_t cycle = 0;
  auto run_cycle = [&] {
    for (const auto& batch : w.cycles[cycle++ % w.cycles.size()])
      for (const Hypothesis& h : batch) {
        octomap::OcTreeKey key;
        if (tree.coordToKeyChecked(h.p_W.x(), h.p_W.y(), h.p_W.z(), key)) tree.updateNode(key, true, false);
      }
  };
  for (int i = 0; i < 40; ++i) run_cycle();
  CycleTimes times;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    run_cycle();
    times.us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  times.Report(state);
  state.counters["voxels"] = static_cast<double>(tree.getNumLeafNodes());
}

void BM_FuseBlobs(benchmark::State& s) { FuseWorkload(s, Blobs(), Retention::kReplace); }
void BM_FuseBlobsAccumulate(benchmark::State& s) { FuseWorkload(s, Blobs(), Retention::kAccumulate); }
void BM_OcTreeUpdateNodeBlobs(benchmark::State& s) { OcTreeWorkload(s, Blobs(), true); }
void BM_OcTreeUpdateNodeBlobsUnsaturated(benchmark::State& s) { OcTreeWorkload(s, Blobs(), false); }
void BM_FuseCube(benchmark::State& s) { FuseWorkload(s, Cube(), Retention::kReplace); }
void BM_OcTreeUpdateNodeCube(benchmark::State& s) { OcTreeWorkload(s, Cube(), true); }

// (c) 5,000 occupied voxels in 3 clusters.
void CondenseWorkload(benchmark::State& state, const CondenserSpec& spec) {
  HypothesisSpace space{HypothesisSpaceSpec{}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.2, 0.9);
  // Three balls of 1667, 1667 and 1666 voxels (5,000 in all), 20 cm apart: the offsets
  // nearest each centre first.
  std::vector<Eigen::Vector3i> offsets;
  for (int x = -9; x <= 9; ++x)
    for (int y = -9; y <= 9; ++y)
      for (int z = -9; z <= 9; ++z) offsets.emplace_back(x, y, z);
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return a.squaredNorm() < b.squaredNorm(); });
  const int centres[3][3] = {{0, 0, 0}, {40, 0, 0}, {0, 40, 0}};
  int total = 0;
  for (int c = 0; c < 3; ++c) {
    const int count = c < 2 ? 1667 : 1666;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d p =
          (Eigen::Vector3d(centres[c][0], centres[c][1], centres[c][2]) + offsets[i].cast<double>() +
           Eigen::Vector3d::Constant(0.5)) * 0.005;
      Entry e;
      e.source = SourceId(1);
      e.likelihood = u(rng);
      space.FindOrInsert(*space.grid().KeyOf(p)).entries.push_back(e);
      ++total;
    }
  }
  CondenseScratch scratch;
  std::vector<Contact> contacts;
  Condense(spec, space, &scratch, &contacts);  // warm-up
  CycleTimes times;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    Condense(spec, space, &scratch, &contacts);
    times.us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(contacts.data());
  }
  if (!spec.split && contacts.size() != 3) state.SkipWithError("expected 3 clusters");
  times.Report(state);
  state.counters["voxels"] = total;
  state.counters["contacts"] = static_cast<double>(contacts.size());
}

void BM_Condense5000(benchmark::State& s) { CondenseWorkload(s, CondenserSpec{}); }
// The service's condenser (config/service_fusion.yaml): the centroid above half the peak and
// clusters split at their valleys — here the likelihoods are uniform noise, so the split
// finds many small parts, its worst case.
void BM_Condense5000Split(benchmark::State& s) {
  CondenserSpec spec;
  spec.peak_fraction = 0.5;
  spec.split = true;
  CondenseWorkload(s, spec);
}

BENCHMARK(BM_FuseBlobs)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_OcTreeUpdateNodeBlobs)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_OcTreeUpdateNodeBlobsUnsaturated)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_FuseBlobsAccumulate)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_FuseCube)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_OcTreeUpdateNodeCube)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_Condense5000)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_Condense5000Split)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

}  // namespace
}  // namespace contactfusion::fusion

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  contactfusion::bench::SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto& p50 = reporter.p50;
  auto& p99 = reporter.p99;
  std::printf("\nSummary, per cycle of %d hypotheses (median / p99), this machine:\n", contactfusion::fusion::kPerCycle);
  for (const auto& [name, us] : p50) {
    if (name.rfind("BM_Condense5000", 0) == 0) continue;
    std::printf("  %-38s %8.1f / %8.1f us   %6.1f ns per hypothesis\n", name.c_str(), us, p99[name],
                us * 1000.0 / contactfusion::fusion::kPerCycle);
  }
  auto ratio = [&](const char* ours, const char* base) {
    if (!p50.count(base) || !p50.count(ours) || p50[ours] <= 0) return;
    std::printf("  ratio %-32s / %-38s = %.1fx\n", base, ours, p50[base] / p50[ours]);
  };
  ratio("BM_FuseBlobs", "BM_OcTreeUpdateNodeBlobs");
  ratio("BM_FuseBlobs", "BM_OcTreeUpdateNodeBlobsUnsaturated");
  ratio("BM_FuseBlobsAccumulate", "BM_OcTreeUpdateNodeBlobs");
  ratio("BM_FuseBlobsAccumulate", "BM_OcTreeUpdateNodeBlobsUnsaturated");
  ratio("BM_FuseCube", "BM_OcTreeUpdateNodeCube");
  if (p50.count("BM_Condense5000"))
    std::printf("  %-38s %8.1f / %8.1f us per condensation of 5,000 voxels\n", "BM_Condense5000", p50["BM_Condense5000"],
                p99["BM_Condense5000"]);
  if (p50.count("BM_Condense5000Split"))
    std::printf("  %-38s %8.1f / %8.1f us, split at valleys (%.2fx the plain clustering)\n", "BM_Condense5000Split",
                p50["BM_Condense5000Split"], p99["BM_Condense5000Split"],
                p50.count("BM_Condense5000") ? p50["BM_Condense5000Split"] / p50["BM_Condense5000"] : 0.0);
  benchmark::Shutdown();
  return 0;
}
