#include "contactfusion/cli/simrobot_command.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <mutex>
#include <ostream>
#include <thread>
#include <unordered_map>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/client/contacts_client.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/server/reading_publisher.hpp"
#include "contactfusion/validation/runner.hpp"
#include "contactfusion/validation/scenario.hpp"
#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

Json V(const client::Vec3& v) { return Json::array({v[0], v[1], v[2]}); }

// A received cycle in replay's format (its "cycles" entries without the surprises), so the two
// compare field by field.
Json CycleJson(const client::Contacts& c) {
  Json cycle;
  cycle["stamp_ns"] = c.stamp_ns;
  Json contacts = Json::array();
  for (const client::Contact& a : c.contacts) {
    Json o;
    o["id"] = a.id;
    o["link"] = a.link.empty() ? Json(nullptr) : Json(a.link);
    o["object"] = a.object.empty() ? Json(nullptr) : Json(a.object);
    o["centroid"] = V(a.point_world);
    o["point_in_link"] = V(a.point_link);
    o["normal"] = V(a.normal);
    o["sigma_m"] = a.sigma;
    o["peak_likelihood"] = a.peak_likelihood;
    o["total_likelihood"] = a.total_likelihood;
    o["confidence"] = a.confidence;
    o["force"] = a.force ? V(*a.force) : Json(nullptr);
    o["sources"] = a.sources;
    contacts.push_back(std::move(o));
  }
  cycle["contacts"] = std::move(contacts);
  Json events = Json::array();
  for (const auto& [id, made] : c.events) events.push_back({{"kind", made ? "made" : "broken"}, {"id", id}});
  cycle["events"] = std::move(events);
  return cycle;
}

// What the callback thread hands the publishing thread.
struct Received {
  std::mutex mutex;
  std::condition_variable changed;
  std::int64_t newest_ns{-1};
  std::vector<client::Contacts> cycles;
  std::unordered_map<std::int64_t, Clock::time_point> published;  // wrench stamp → publish time
  std::vector<double> latencies_us;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// `r` with every stamp moved on by `offset_ns` (its image copied).
Reading Shifted(const Reading& r, std::int64_t offset_ns) {
  Reading s = r;
  s.stamp = Timestamp(r.stamp.ns() + offset_ns);
  s.wrench.stamp = Timestamp(r.wrench.stamp.ns() + offset_ns);
  s.tactile.stamp = Timestamp(r.tactile.stamp.ns() + offset_ns);
  if (r.depth) {
    auto image = std::make_shared<generators::DepthImage>(*r.depth);
    image->stamp = Timestamp(r.depth->stamp.ns() + offset_ns);
    s.depth = std::move(image);
  }
  return s;
}

}  // namespace

int RunSimRobot(const SimRobotOptions& options, std::ostream& out, std::ostream& err) {
  ScenarioConfig scenario;
  SimulatedRun run;
  std::vector<std::string> objects;
  try {
    scenario = LoadScenario(options.scenario.empty() ? DataFile("config/scenarios/builtin.yaml") : options.scenario);
    for (const auto& o : LoadObjects(scenario.objects))
      if (!o.environment) objects.push_back(o.name);
    out << "contactfusion simrobot: simulating the touches of " << scenario.name << ", seed " << options.seed << std::endl;
    run = SimulateTouches(scenario, options.seed, options.jobs, options.touches);
  } catch (const LoadError& e) {
    err << "contactfusion simrobot: " << e.what() << '\n';
    return 2;
  }
  PendingFiles pending;  // renamed into place when the run has ended, so a failed run replaces nothing
  std::ofstream output;
  if (!options.output.empty()) {
    output.open(pending.Add(options.output), std::ios::trunc);
    if (!output.good()) {
      err << "contactfusion simrobot: " << options.output << ": cannot write the output\n";
      return 1;
    }
  }
  Received received;
  std::ofstream latency_file;
  if (!options.latency_file.empty()) {
    latency_file.open(pending.Add(options.latency_file), std::ios::trunc);
    if (!latency_file.good()) {
      err << "contactfusion simrobot: " << options.latency_file << ": cannot write the latencies\n";
      return 1;
    }
  }
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<client::ContactsClient> client;
  std::unique_ptr<server::ReadingPublisher> publisher;
  try {
    dds::Remappings remaps;
    for (const std::string& r : options.remaps) remaps.Add(r);
    const scene::Robot robot = LoadRobot(scenario.robot);
    participant = std::make_unique<dds::Participant>(options.domain, options.security_dir);
    publisher = std::make_unique<server::ReadingPublisher>(*participant, dds::NormalizeNamespace(options.ns), robot.tactile_pads, objects, remaps);
    // The client on the publisher's participant, made after its writers: the handshake below
    // then proves the server knows them all.
    client = std::make_unique<client::ContactsClient>(*participant, options.ns);
  } catch (const std::exception& e) {
    err << "contactfusion simrobot: " << e.what() << '\n';
    return 2;
  }
  client->OnContacts([&](const client::Contacts& c) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(received.mutex);
    if (options.latency)
      if (auto it = received.published.find(c.stamp_ns); it != received.published.end()) {
        received.latencies_us.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
        if (latency_file.is_open()) latency_file << c.stamp_ns << ' ' << received.latencies_us.back() << '\n';
        received.published.erase(it);
      }
    received.newest_ns = std::max(received.newest_ns, c.stamp_ns);
    received.cycles.push_back(c);
    received.changed.notify_all();
  });
  const auto wait = std::chrono::milliseconds(static_cast<int>(options.wait_s * 1000));
  const auto give_up = Clock::now() + wait;
  // Matched here is our side of the discovery only; until the server has matched us too, it
  // drops our inputs and writes its cycles past our reader (seen under load: the first
  // wrench's cycle never came). A reset answered proves the server knows every endpoint of
  // this participant made before the reset's, so one is asked until it is.
  bool found = false;
  while (!found) {
    if (Clock::now() >= give_up) {
      err << "contactfusion simrobot: no server on namespace " << options.ns << " within " << options.wait_s
          << " s (is `contactfusion serve` running with the same --namespace and domain?)\n";
      return 4;
    }
    found = publisher->Matched() && client->WaitForServer(std::chrono::milliseconds(10)) &&
            client->Reset(std::chrono::milliseconds(200)).success;
  }
  out << "contactfusion simrobot: server found; " << run.touches.size() << " touches, "
      << (options.fast ? "as fast as the server keeps up" : "in real time") << std::endl;

  std::uint64_t wrenches = 0, lost = 0;
  std::vector<TouchOutcome> outcomes;
  std::deque<TouchRowResult> results;  // stable addresses for outcomes
  std::size_t written = 0;
  // --repeat: the touches again, every stamp moved on by the span of one pass (a soak).
  const std::int64_t first_ns = run.touches.empty() ? 0 : run.touches.front().readings.front().stamp.ns();
  const std::int64_t span_ns = run.touches.empty() ? 0 : run.touches.back().readings.back().stamp.ns() - first_ns + 1'000'000'000;
  const double origin_s = static_cast<double>(first_ns) * 1e-9 + options.time_offset_s;  // the first stamp published
  const auto wall_start = Clock::now();
  double skipped_s = 0;  // the gaps between touches are not waited for in real time
  std::optional<double> previous_s;
  bool out_of_time = false;
  for (int pass = 0; pass < std::max(1, options.repeat) && !out_of_time; ++pass)
  for (std::size_t ti = 0; ti < run.touches.size() && !out_of_time; ++ti) {
    const SimulatedTouch& touch = run.touches[ti];
    const std::int64_t offset_ns = pass * span_ns + static_cast<std::int64_t>(std::llround(options.time_offset_s * 1e9));
    double next_pose_s = -1;
    Reading shifted;
    for (std::size_t k = 0; k < touch.readings.size(); ++k) {
      const Reading& r = offset_ns == 0 ? touch.readings[k] : (shifted = Shifted(touch.readings[k], offset_ns));
      const double t = ToSeconds(r.stamp);
      if (previous_s && t - *previous_s > 0.1) skipped_s += t - *previous_s - 0.001;
      previous_s = t;
      if (options.duration_s > 0 && t - origin_s - skipped_s > options.duration_s) {
        out_of_time = true;
        break;
      }
      if (!options.fast) std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t - origin_s - skipped_s)));
      if (t >= next_pose_s) {  // the perception's estimates, at 10 Hz
        for (const auto& [name, pose] : run.mirror_poses) {
          Reading p;
          p.kind = Reading::Kind::kObjectPose;
          p.stamp = r.stamp;
          p.object = name;
          p.object_pose = pose;
          p.object_pose.stamp = r.stamp;
          publisher->Publish(p);
        }
        next_pose_s = t + 0.1;
      }
      if (r.kind == Reading::Kind::kTare) {
        const auto result = client->Tare();
        if (!result.success) err << "contactfusion simrobot: tare: " << result.message << '\n';
        continue;
      }
      if (options.latency && r.kind == Reading::Kind::kWrench) {
        std::lock_guard<std::mutex> lock(received.mutex);
        received.published[r.stamp.ns()] = Clock::now();
      }
      publisher->Publish(r);
      if (k == 0) {  // the fusion starts afresh at each touch, as in the validation
        const auto result = client->Reset();
        if (!result.success) err << "contactfusion simrobot: reset: " << result.message << '\n';
      }
      if (r.kind == Reading::Kind::kWrench) {
        ++wrenches;
        if (options.fast) {
          std::unique_lock<std::mutex> lock(received.mutex);
          if (!received.changed.wait_for(lock, std::chrono::seconds(1), [&] { return received.newest_ns >= r.stamp.ns(); })) ++lost;
        }
      }
    }
    // The touch's figures at its measuring cycle (the first at or after the stop).
    std::this_thread::sleep_for(std::chrono::milliseconds(options.fast ? 0 : 50));
    std::lock_guard<std::mutex> lock(received.mutex);
    for (; written < received.cycles.size(); ++written)
      if (output.is_open()) output << CycleJson(received.cycles[written]).dump() << '\n';
    if (touch.dropped) {
      out << "touch " << touch.index << " (" << touch.object << "): not scored: " << touch.drop_reason << '\n';
      continue;
    }
    TouchRowResult& result = results.emplace_back();
    const double stop_s = touch.stop_s + static_cast<double>(offset_ns) * 1e-9;
    for (const client::Contacts& c : received.cycles) {
      if (static_cast<double>(c.stamp_ns) * 1e-9 < stop_s - 1e-9) continue;
      for (const client::Contact& a : c.contacts) {
        ReportedContact rc;
        rc.centroid_W = Eigen::Vector3d(a.point_world[0], a.point_world[1], a.point_world[2]);
        rc.sigma_m = a.sigma;
        rc.total_likelihood = a.total_likelihood;
        rc.peak_likelihood = a.peak_likelihood;
        rc.confidence = a.confidence;
        rc.sources = a.sources;
        rc.link = a.link;
        result.contacts.push_back(rc);
      }
      result.measured = true;
      break;
    }
    ScoreTouch(touch.ground_truth_W, scenario.protocol.detect_radius, &result);
    outcomes.push_back({static_cast<int>(touch.ground_truth_W.size()), &result});
    char line[200];
    std::snprintf(line, sizeof line, "touch %d (%s): %zu contact(s), %zu of %zu region(s) matched", touch.index, touch.object.c_str(),
                  result.contacts.size(), result.match.size(), touch.ground_truth_W.size());
    out << line;
    if (result.detected) {
      std::snprintf(line, sizeof line, ", error %.2f cm", 100 * result.error_m);
      out << line;
    }
    out << std::endl;
    received.cycles.clear();  // scored and written: a long run keeps no more than one touch's
    written = 0;
  }
  char line[240];
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last cycles in flight
  {
    std::lock_guard<std::mutex> lock(received.mutex);
    for (; written < received.cycles.size(); ++written)
      if (output.is_open()) output << CycleJson(received.cycles[written]).dump() << '\n';
  }
  client->OnContacts(nullptr);
  if (options.latency) {
    std::lock_guard<std::mutex> lock(received.mutex);
    const auto& v = received.latencies_us;
    std::snprintf(line, sizeof line, "contactfusion simrobot: latency wrench published -> its contacts received: p50 %.0f us, p99 %.0f us, max %.0f us over %zu cycles; %zu never arrived\n",
                  Percentile(v, 0.5), Percentile(v, 0.99), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()), v.size(), received.published.size());
    out << line;
    if (options.latencies_us) *options.latencies_us = v;
    if (options.lost) *options.lost = received.published.size();
  }
  RowResult row;
  SummarizeTouches(outcomes, scenario.protocol.detect_radius, 0.02, &row);
  std::snprintf(line, sizeof line,
                "contactfusion simrobot: %d of %d touches detected, error %.2f cm, recall %.2f, precision %.2f; "
                "%llu wrenches sent, %llu cycles received",
                row.detected, row.total, 100 * row.error_mean_m, row.recall, row.precision, static_cast<unsigned long long>(wrenches),
                static_cast<unsigned long long>(client->received()));
  out << line;
  if (options.fast) out << ", " << lost << " without their cycle within 1 s";
  out << '\n';
  if (output.is_open()) {
    output.close();
    if (!output.good()) {
      err << "contactfusion simrobot: " << options.output << ": cannot write the output\n";
      return 1;
    }
  }
  latency_file.close();
  if (auto failure = pending.Commit()) {
    err << "contactfusion simrobot: " << *failure << '\n';
    return 1;
  }
  return 0;
}

}  // namespace contactfusion::predictor
