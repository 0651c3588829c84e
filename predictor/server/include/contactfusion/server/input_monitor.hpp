#pragma once
/// @file
/// What the server knows of each input topic: messages received and refused (by reason), the
/// rate over the last report period, the last stamp; warnings once per input when its stamps
/// jump backwards or lie far from the other inputs'. The cycle time of the fusion (each
/// delivery that completed a cycle), p50 and p99 per period. All of it reported as
/// diagnostic_msgs/DiagnosticArray.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::server {

/// A fixed-size histogram of durations (µs), 1 % wide bins from 1 µs to 100 s: quantiles of
/// a run of any length in constant memory (a server runs for days).
class DurationHistogram {
 public:
  void Add(double us);
  void Add(const std::vector<double>& us) {
    for (double v : us) Add(v);
  }
  /// The q-quantile (0..1) to within a bin (1 %); 0 when empty.
  double Quantile(double q) const;
  std::uint64_t count() const { return count_; }

 private:
  static constexpr int kBins = 1853;  // ln(1e8) / ln(1.01)
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_{0};
};

class InputMonitor {
 public:
  /// An input whose stamps lie this far from the newest of the other inputs' ...
  static constexpr double kFarSeconds = 1.0;
  /// ... for this many messages in a row is reported (a jump that every input makes, as
  /// after a pause of the robot, resolves within a few messages).
  static constexpr int kFarMessages = 100;

  /// Adds an input; @return its index.
  int AddInput(std::string name);
  /// A message of input `i` with `stamp` arrived. @return a warning to print, once per input
  /// and kind (backwards, far from the others).
  std::optional<std::string> Received(int i, Timestamp stamp);
  /// A message of input `i` without a stamp of its own (a command) arrived.
  void Received(int i);
  /// An input that has sent before and then nothing for this long (wall clock) is reported
  /// silent — a publisher that died — and reported again when it resumes.
  static constexpr double kSilentSeconds = 0.5;
  /// The inputs that fell silent or resumed since the last call (`now_s`: a steady clock).
  std::vector<std::string> CheckSilence(double now_s);
  /// Input `i`'s message was refused: by the service (after Received), or on arrival by the
  /// conversion (`on_arrival`: counted as received too).
  void Refused(int i, const Refusal& why, bool on_arrival = false);
  /// The wall-clock time a cycle took (µs).
  void CycleTime(double us) { cycle_us_.push_back(us); }
  /// A wrench's way (µs, from the writer's DDS source timestamp: the same clock on one host,
  /// synchronised clocks across hosts): until it was taken, and until its contacts were written.
  void WrenchLatency(double to_taken_us, double to_published_us) {
    taken_us_.push_back(to_taken_us);
    published_us_.push_back(to_published_us);
  }
  /// The report of the period since the previous one, `period_s` long (rates, cycle p50/p99),
  /// with each fused source's health. Starts a new period.
  void Report(const predictor::PredictionService& service, double period_s, Timestamp now);
  const dds::msg::DiagnosticArray& message() const { return array_; }
  /// Per input: (name, received, refused) since the start.
  struct Totals {
    std::string name;
    std::uint64_t received{0}, refused{0};
  };
  std::vector<Totals> totals() const;
  /// The cycle times of every period so far (µs), for the final summary.
  const DurationHistogram& all_cycle_us() const { return all_cycle_us_; }
  /// The wrench latencies (µs) of every period so far: to taken, to contacts published.
  const DurationHistogram& all_taken_us() const { return all_taken_us_; }
  const DurationHistogram& all_published_us() const { return all_published_us_; }

 private:
  struct Input {
    std::string name;
    std::uint64_t received{0}, refused{0}, in_period{0};
    std::array<std::uint64_t, kRefusalKinds> by_kind{};
    std::optional<Timestamp> last;
    bool warned_backwards{false}, warned_far{false};
    int far_in_a_row{0};
    double last_wall_s{-1};  // when a message last arrived (steady clock); -1: never
    bool silent{false};
  };
  std::vector<Input> inputs_;
  std::vector<double> cycle_us_, taken_us_, published_us_;  // this period's
  DurationHistogram all_cycle_us_, all_taken_us_, all_published_us_;
  // The message and what it views (rebuilt once per period).
  dds::msg::DiagnosticArray array_{};
  std::string frame_;
  std::vector<dds::msg::DiagnosticStatus> status_;
  std::vector<std::vector<dds::msg::KeyValue>> values_;
  std::vector<std::string> strings_;  // reserved before use: the views stay valid
};

/// The q-quantile (0..1) of `v` (sorted copy; 0 when empty).
double Quantile(std::vector<double> v, double q);

}  // namespace contactfusion::server
