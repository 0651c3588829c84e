#pragma once
// A console reporter that also keeps, per benchmark (name without "/min_time:…"), its mean
// time per iteration and the p50_us / p99_us counters, so main() can print ratios.

#include <benchmark/benchmark.h>

#include <map>
#include <string>

namespace contactfusion::bench {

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
