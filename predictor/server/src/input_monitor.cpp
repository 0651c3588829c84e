#include "contactfusion/server/input_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>

#include "contactfusion/dds/entity.hpp"

namespace contactfusion::server {
namespace {

constexpr std::uint8_t kOk = 0, kWarn = 1, kStale = 3;

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - (q > 0 ? 1 : 0));
  return v[i];
}

void DurationHistogram::Add(double us) {
  const double v = std::isfinite(us) ? std::max(us, 1.0) : 1e8;
  const int bin = std::min(kBins - 1, static_cast<int>(std::log(v) / std::log(1.01)));
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
}

double DurationHistogram::Quantile(double q) const {
  if (count_ == 0) return 0;
  const std::uint64_t rank = std::min(count_, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))) + (q > 0 ? 0 : 1));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) return std::pow(1.01, b + 0.5);  // the bin's middle
  }
  return std::pow(1.01, kBins);
}

int InputMonitor::AddInput(std::string name) {
  inputs_.push_back(Input{});
  inputs_.back().name = std::move(name);
  return static_cast<int>(inputs_.size()) - 1;
}

std::optional<std::string> InputMonitor::Received(int i, Timestamp stamp) {
  Input& in = inputs_[static_cast<std::size_t>(i)];
  ++in.received;
  ++in.in_period;
  in.last_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  std::optional<Timestamp> others;  // the newest stamp of the other inputs
  for (const Input& o : inputs_)
    if (&o != &in && o.last && (!others || *o.last > *others)) others = o.last;
  const double offset = others ? ToSeconds(stamp) - ToSeconds(*others) : 0.0;
  in.far_in_a_row = std::abs(offset) > kFarSeconds ? in.far_in_a_row + 1 : 0;
  std::optional<std::string> warning;
  if (in.last && stamp < *in.last && !in.warned_backwards) {
    in.warned_backwards = true;
    warning = in.name + ": stamps jump backwards (" + Number(ToSeconds(stamp)) + " s after " + Number(ToSeconds(*in.last)) +
              " s); such messages are refused as stale (warned once)";
  } else if (in.far_in_a_row >= kFarMessages && !in.warned_far) {
    in.warned_far = true;
    warning = in.name + ": stamps lie " + Number(offset) + " s from the other inputs' for " + std::to_string(kFarMessages) +
              " messages; is its clock the same? (warned once)";
  }
  if (!in.last || stamp > *in.last) in.last = stamp;
  return warning;
}

void InputMonitor::Received(int i) {
  Input& in = inputs_[static_cast<std::size_t>(i)];
  ++in.received;
  ++in.in_period;
}

std::vector<std::string> InputMonitor::CheckSilence(double now_s) {
  std::vector<std::string> out;
  for (Input& in : inputs_) {
    if (in.last_wall_s < 0) continue;  // never sent: nothing to miss
    const double quiet = now_s - in.last_wall_s;
    if (!in.silent && quiet > kSilentSeconds) {
      in.silent = true;
      out.push_back(in.name + ": silent for " + Number(quiet) + " s (last stamp " + (in.last ? Number(ToSeconds(*in.last)) : "none") +
                    " s); its publisher may have stopped");
    } else if (in.silent && quiet <= kSilentSeconds) {
      in.silent = false;
      out.push_back(in.name + ": resumed");
    }
  }
  return out;
}

void InputMonitor::Refused(int i, const Refusal& why, bool on_arrival) {
  Input& in = inputs_[static_cast<std::size_t>(i)];
  if (on_arrival) {
    ++in.received;
    ++in.in_period;
  }
  ++in.refused;
  ++in.by_kind[static_cast<std::size_t>(why.kind)];
}

std::vector<InputMonitor::Totals> InputMonitor::totals() const {
  std::vector<Totals> out;
  for (const Input& in : inputs_) out.push_back({in.name, in.received, in.refused});
  return out;
}

void InputMonitor::Report(const predictor::PredictionService& service, double period_s, Timestamp now) {
  const auto health = service.Health();
  const std::size_t n_status = inputs_.size() + health.size() + 1;
  status_.assign(n_status, dds::msg::DiagnosticStatus{});
  values_.assign(n_status, {});
  strings_.clear();
  strings_.reserve(64 * n_status);  // no reallocation: the messages view these strings
  auto text = [&](std::string s) { strings_.push_back(std::move(s)); return dds::View(strings_.back()); };
  auto value = [&](std::size_t k, const std::string& key, const std::string& v) {
    values_[k].push_back({text(key), text(v)});
  };
  std::size_t k = 0;
  // The fusion itself: cycle time over the period.
  {
    const double p50 = Quantile(cycle_us_, 0.5), p99 = Quantile(cycle_us_, 0.99);
    value(k, "cycles", std::to_string(cycle_us_.size()));
    value(k, "cycle_time_p50_us", Number(p50));
    value(k, "cycle_time_p99_us", Number(p99));
    value(k, "wrench_to_taken_p50_us", Number(Quantile(taken_us_, 0.5)));
    value(k, "wrench_to_taken_p99_us", Number(Quantile(taken_us_, 0.99)));
    value(k, "wrench_to_contacts_p50_us", Number(Quantile(published_us_, 0.5)));
    value(k, "wrench_to_contacts_p99_us", Number(Quantile(published_us_, 0.99)));
    status_[k].level = cycle_us_.empty() ? kStale : kOk;
    status_[k].name = text("contactfusion: fusion");
    status_[k].message = text(cycle_us_.empty() ? "no cycle (no F/T reading) this period" : "cycling");
    ++k;
  }
  for (const Input& in : inputs_) {
    value(k, "rate_hz", Number(period_s > 0 ? static_cast<double>(in.in_period) / period_s : 0));
    value(k, "received", std::to_string(in.received));
    value(k, "refused", std::to_string(in.refused));
    value(k, "last_stamp", in.last ? Number(ToSeconds(*in.last)) : std::string("none"));
    for (std::size_t r = 0; r < kRefusalKinds; ++r)
      if (in.by_kind[r] > 0) value(k, std::string("refused_") + std::string(NameOfEnum(static_cast<RefusalKind>(r))), std::to_string(in.by_kind[r]));
    value(k, "silent", in.silent ? "true" : "false");
    status_[k].level = in.in_period == 0 || in.silent ? kStale : (in.refused > 0 ? kWarn : kOk);
    status_[k].name = text("contactfusion: input " + in.name);
    status_[k].message = text(in.in_period == 0 ? "silent this period" : (in.refused > 0 ? "some messages refused" : "ok"));
    ++k;
  }
  for (const fusion::SourceStatus& s : health) {
    value(k, "active", s.active ? "true" : "false");
    value(k, "batches", std::to_string(s.batches));
    value(k, "last_stamp", s.last_stamp ? Number(ToSeconds(*s.last_stamp)) : std::string("none"));
    for (fusion::RejectReason r : fusion::kAllRejectReasons)  // the fusion's own rejections, since plugged
      if (s.rejected[r] > 0) value(k, "rejected_" + std::string(fusion::ReasonName(r)), std::to_string(s.rejected[r]));
    status_[k].level = s.active ? kOk : kStale;
    status_[k].name = text("contactfusion: source " + s.name);
    status_[k].message = text(s.active ? "active" : "inactive");
    ++k;
  }
  for (std::size_t i = 0; i < n_status; ++i) {
    status_[i].hardware_id = text("contactfusion");
    dds::View(&status_[i].values, values_[i]);
  }
  frame_.clear();
  array_.header.stamp = dds::msg::TimeFromNs(now.ns());
  array_.header.frame_id = dds::View(frame_);
  dds::View(&array_.status, status_);
  for (Input& in : inputs_) in.in_period = 0;
  all_cycle_us_.Add(cycle_us_);
  cycle_us_.clear();
  all_taken_us_.Add(taken_us_);
  all_published_us_.Add(published_us_);
  taken_us_.clear();
  published_us_.clear();
}

}  // namespace contactfusion::server
