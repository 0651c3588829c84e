#pragma once
// Shared by the benchmarks: per-call times reported as p50/p99/max counters, and a console
// reporter that keeps each benchmark's (name without "/min_time:…") mean time and p50_us /
// p99_us, so main() can print ratios.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace contactfusion::bench {

/// Per-call times of one benchmark (µs), reported as its p50_us, p99_us and max_us counters.
struct CycleTimes {
  std::vector<double> us;
  void Report(benchmark::State& state) const {
    std::vector<double> sorted = us;
    std::sort(sorted.begin(), sorted.end());
    if (sorted.empty()) return;
    state.counters["p50_us"] = sorted[sorted.size() / 2];
    state.counters["p99_us"] = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    state.counters["max_us"] = sorted.back();
  }
};


class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      std::string name = r.benchmark_name();
      name = name.substr(0, name.find('/'));
      mean_us[name] = r.GetAdjustedRealTime();
      auto p50_it = r.counters.find("p50_us");
      if (p50_it != r.counters.end()) p50[name] = p50_it->second.value;
      auto p99_it = r.counters.find("p99_us");
      if (p99_it != r.counters.end()) p99[name] = p99_it->second.value;
    }
  }
  std::map<std::string, double> mean_us, p50, p99;
};

}  // namespace contactfusion::bench
