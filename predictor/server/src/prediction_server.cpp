#include "contactfusion/server/prediction_server.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>
#include <optional>
#include <ostream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/dds/ros_names.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/server/cycle_messages.hpp"
#include "contactfusion/server/depth_thread.hpp"
#include "contactfusion/server/hypothesis_sharing.hpp"
#include "contactfusion/server/input_monitor.hpp"
#include "contactfusion/server/input_reorder.hpp"
#include "contactfusion/server/marker_messages.hpp"
#include "contactfusion/server/message_readings.hpp"
#include "contactfusion/server/reading_recorder.hpp"

namespace contactfusion::server {
namespace {

using Clock = std::chrono::steady_clock;
namespace msg = dds::msg;
using predictor::Reading;

// A ROS 2 service on its request and reply topics.
template <class Request, class Response>
struct Service {
  dds::Reader<Request> requests;
  dds::Writer<Response> replies;
  Service(const dds::Participant& p, const std::string& ros_name)
      : requests(p, msg::Descriptor<Request>(), dds::RequestTopicName(ros_name), dds::kReliableQos),
        replies(p, msg::Descriptor<Response>(), dds::ReplyTopicName(ros_name), dds::kReliableQos) {}
};

}  // namespace

struct PredictionServer::Impl {
  ServerOptions options;
  std::ostream* log;
  std::unique_ptr<predictor::PredictionService> service;
  dds::Participant participant;
  dds::Remappings remaps;
  std::vector<TopicInfo> topics;

  // Inputs.
  std::optional<dds::Reader<msg::JointState>> joint_states;
  std::optional<dds::Reader<msg::WrenchStamped>> wrench;
  std::optional<dds::Reader<msg::TactileArray>> tactile;
  std::optional<dds::Reader<msg::Image>> depth;
  std::optional<dds::Reader<msg::ObjectPoseArray>> object_poses;
  std::vector<std::pair<std::string, dds::Reader<msg::PoseWithCovarianceStamped>>> object_pose;  // per mirror object
  std::optional<Service<msg::TriggerRequest, msg::TriggerResponse>> tare, reset;
  std::optional<Service<msg::PlugRequest, msg::PlugResponse>> plug;
  std::optional<Service<msg::UnplugRequest, msg::UnplugResponse>> unplug;
  // Outputs.
  std::optional<dds::Writer<msg::ContactArray>> contacts;
  std::optional<dds::Writer<msg::SurpriseArray>> surprises;
  std::optional<dds::Writer<msg::ObjectPoseArray>> refined;
  std::optional<dds::Writer<msg::MarkerArray>> markers;
  std::optional<dds::Writer<msg::DiagnosticArray>> diagnostics;

  JointStateReader joint_reader;
  std::unique_ptr<TactileReader> tactile_reader;
  InputMonitor monitor;
  int in_joints{0}, in_wrench{0}, in_tactile{0}, in_depth{0}, in_poses{0}, in_commands{0};
  CycleMessages cycle_messages;
  MarkerMessages marker_messages;
  std::unique_ptr<ReadingRecorder> recorder;
  std::unique_ptr<InputReorder> reorder;
  std::vector<TakenReading> released;
  std::vector<predictor::CycleOutput> taken;
  std::vector<predictor::AttributedContact> latest_contacts;
  std::optional<Timestamp> latest_stamp, latest_cycle;
  std::uint64_t cycles{0}, publish_failures{0};
  std::optional<dds::Writer<msg::HypothesisBatch>> hypotheses;
  std::unique_ptr<BatchSharer> sharer;
  std::vector<std::unique_ptr<SharePeer>> peers;
  int in_shared{0};
  std::unique_ptr<dds::WaitSet> waitset;
  std::unique_ptr<DepthThread> depth_thread;
  std::deque<DepthJob> depth_done;

  Impl(const ServerOptions& o, std::ostream* l)
      : options(o), log(l), participant(o.domain, o.security_dir), cycle_messages(o.frame_id), marker_messages(o.frame_id) {
    for (const std::string& r : o.remaps) remaps.Add(r);
    options.ns = dds::NormalizeNamespace(o.ns);
    service = std::make_unique<predictor::PredictionService>(predictor::LoadServiceSetup(o.config));
    reorder = std::make_unique<InputReorder>(service->mirror().robot().force_torque.has_value(),
                                             std::chrono::milliseconds(o.reorder_hold_ms));
    const scene::Robot& robot = service->mirror().robot();
    tactile_reader = std::make_unique<TactileReader>(robot.tactile_pads);
    auto name = [&](const std::string& relative, const std::string& type, const char* qos, const char* role) {
      const std::string ros = remaps.Resolve(options.ns, relative);
      topics.push_back({ros, type, qos, role});
      return ros;
    };
    auto topic = [&](const std::string& relative, const std::string& type, const char* qos, const char* role) {
      return dds::TopicName(name(relative, type, qos, role));
    };
    const auto sensor = dds::kSensorInputQos, reliable = dds::kReliableQos;
    joint_states.emplace(participant, msg::Descriptor<msg::JointState>(), topic("joint_states", "sensor_msgs/msg/JointState", "sensor", "in"), sensor);
    in_joints = monitor.AddInput("joint_states");
    wrench.emplace(participant, msg::Descriptor<msg::WrenchStamped>(), topic("wrench", "geometry_msgs/msg/WrenchStamped", "sensor", "in"), sensor);
    in_wrench = monitor.AddInput("wrench");
    tactile.emplace(participant, msg::Descriptor<msg::TactileArray>(), topic("tactile", "contactfusion_msgs/msg/TactileArray", "sensor", "in"), sensor);
    in_tactile = monitor.AddInput("tactile");
    depth.emplace(participant, msg::Descriptor<msg::Image>(), topic("depth/image", "sensor_msgs/msg/Image", "sensor", "in"), sensor);
    in_depth = monitor.AddInput("depth/image");
    object_poses.emplace(participant, msg::Descriptor<msg::ObjectPoseArray>(), topic("object_poses", "contactfusion_msgs/msg/ObjectPoseArray", "sensor", "in"), sensor);
    in_poses = monitor.AddInput("object poses");
    for (const scene::SceneObject& obj : service->mirror().objects()) {
      const std::string relative = "objects/" + obj.name + "/pose";
      try {
        object_pose.emplace_back(obj.name, dds::Reader<msg::PoseWithCovarianceStamped>(
                                               participant, msg::Descriptor<msg::PoseWithCovarianceStamped>(),
                                               topic(relative, "geometry_msgs/msg/PoseWithCovarianceStamped", "sensor", "in"), sensor));
      } catch (const std::invalid_argument& e) {
        *log << "contactfusion serve: object '" << obj.name << "' has no pose topic of its own (" << e.what()
             << "); send its pose on object_poses\n";
      }
    }
    in_commands = monitor.AddInput("commands");
    tare.emplace(participant, name("tare", "std_srvs/srv/Trigger", "reliable", "service"));
    reset.emplace(participant, name("reset", "std_srvs/srv/Trigger", "reliable", "service"));
    plug.emplace(participant, name("plug", "contactfusion_msgs/srv/Plug", "reliable", "service"));
    unplug.emplace(participant, name("unplug", "contactfusion_msgs/srv/Unplug", "reliable", "service"));
    contacts.emplace(participant, msg::Descriptor<msg::ContactArray>(), topic("contacts", "contactfusion_msgs/msg/ContactArray", "reliable", "out"), dds::kCyclesQos);
    surprises.emplace(participant, msg::Descriptor<msg::SurpriseArray>(), topic("surprises", "contactfusion_msgs/msg/SurpriseArray", "reliable", "out"), reliable);
    refined.emplace(participant, msg::Descriptor<msg::ObjectPoseArray>(), topic("refined_poses", "contactfusion_msgs/msg/ObjectPoseArray", "reliable", "out"), reliable);
    markers.emplace(participant, msg::Descriptor<msg::MarkerArray>(), topic("markers", "visualization_msgs/msg/MarkerArray", "reliable", "out"), reliable);
    diagnostics.emplace(participant, msg::Descriptor<msg::DiagnosticArray>(), topic("diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "reliable", "out"), reliable);
    if (options.share) {
      hypotheses.emplace(participant, msg::Descriptor<msg::HypothesisBatch>(),
                         topic("hypotheses", "contactfusion_msgs/msg/HypothesisBatch", "reliable", "out"), dds::kCyclesQos);
      sharer = std::make_unique<BatchSharer>(&*hypotheses);
      service->Record(sharer.get());
    }
    in_shared = monitor.AddInput("shared batches");
    for (const std::string& spec : options.share_from) {
      auto [ns_from, X] = ParseSharePeer(spec);
      const std::string ros = ns_from + "/hypotheses";
      topics.push_back({ros, "contactfusion_msgs/msg/HypothesisBatch", "reliable", "in"});
      peers.push_back(std::make_unique<SharePeer>(SharePeer{ns_from.substr(1) + "/", X,
          dds::Reader<msg::HypothesisBatch>(participant, msg::Descriptor<msg::HypothesisBatch>(), dds::TopicName(ros), dds::kCyclesQos)}));
    }
    if (!options.record.empty()) recorder = std::make_unique<ReadingRecorder>(options.record);
    waitset = std::make_unique<dds::WaitSet>(participant);
    if (options.depth_thread)
      if (predictor::DepthPreparer* preparer = service->depth_preparer())
        depth_thread = std::make_unique<DepthThread>(preparer, [this] { waitset->Wake(); });
  }

  void Warn(const std::optional<std::string>& w) {
    if (w) *log << "contactfusion serve: warning: " << *w << '\n';
  }

  // A converted message: refused (counted) or queued for delivery.
  void Queue(int input, std::optional<Refusal> why, Reading&& r, std::string line = "", dds_time_t sent = 0) {
    // A non-finite wrench is refused here, as the service would: held in the reorder it waited
    // out the hold among hundreds of others under a flood, and the cycles were lost meanwhile.
    if (!why && r.kind == Reading::Kind::kWrench && !r.wrench.finite())
      why = Refusal{RefusalKind::kNotFinite, "nan: wrench is not finite"};
    if (why) {
      monitor.Refused(input, *why, true);
      return;
    }
    Warn(monitor.Received(input, r.stamp));
    TakenReading t;
    t.reading = std::move(r);
    t.line = std::move(line);
    t.input = input;
    t.sent_ns = sent;
    t.taken_ns = dds_time();
    reorder->Add(std::move(t), Clock::now());
  }

  void TakeInputs() {
    joint_states->Take([&](const msg::JointState& m, const dds_sample_info_t&) {
      Reading r;
      auto why = joint_reader.Read(m, &r);
      Queue(in_joints, why, std::move(r));
    });
    wrench->Take([&](const msg::WrenchStamped& m, const dds_sample_info_t& info) {
      Reading r;
      auto why = ReadWrench(m, &r);
      Queue(in_wrench, why, std::move(r), "", info.source_timestamp);
    });
    tactile->Take([&](const msg::TactileArray& m, const dds_sample_info_t&) {
      Reading r;
      auto why = tactile_reader->Read(m, &r);
      Queue(in_tactile, why, std::move(r));
    });
    depth->Take([&](const msg::Image& m, const dds_sample_info_t&) {
      Reading r;
      const auto& camera = service->mirror().robot().depth_camera;
      auto why = camera ? ReadDepthImage(m, *camera, &r)
                        : std::optional<Refusal>(Refusal{RefusalKind::kNotConfigured, "the robot config has no depth camera"});
      Queue(in_depth, why, std::move(r));
    });
    object_poses->Take([&](const msg::ObjectPoseArray& m, const dds_sample_info_t&) {
      for (std::uint32_t i = 0; i < m.objects._length; ++i) {
        Reading r;
        std::string line;
        auto why = ReadObjectPose(dds::Text(m.objects._buffer[i].name), m.header, m.objects._buffer[i].pose, &r, &line);
        Queue(in_poses, why, std::move(r), std::move(line));
      }
    });
    for (auto& peer : peers)
      peer->reader.Take([&](const msg::HypothesisBatch& m, const dds_sample_info_t&) {
        Reading r;
        auto why = ReadSharedBatch(m, peer->prefix, peer->X_WP, &r);
        Queue(in_shared, why, std::move(r));
      });
    for (auto& entry : object_pose) {  // not a structured binding: C++17 lambdas cannot capture one (clang refuses)
      const std::string& object = entry.first;
      entry.second.Take([&](const msg::PoseWithCovarianceStamped& m, const dds_sample_info_t&) {
        Reading r;
        std::string line;
        auto why = ReadObjectPose(object, m.header, m.pose, &r, &line);
        Queue(in_poses, why, std::move(r), std::move(line));
      });
    }
  }

  // A depth image goes to the depth thread (recorded as deferred, committed when it is done).
  void DeferDepth(const Reading& r, int input) {
    if (depth_thread->Busy()) {  // not recorded: a replay never sees it either
      monitor.Refused(input, Refusal{RefusalKind::kInvalid, "the depth thread is still busy with earlier images: dropped"});
      return;
    }
    Reading deferred = r;
    deferred.deferred = true;
    if (recorder) recorder->Write(deferred);
    depth_thread->Push(DepthJob{r.depth, service->mirror().kinematics(), {}});
  }

  // Prepared images back into the fusion, in their order.
  void CommitDepth() {
    if (!depth_thread) return;
    depth_thread->TakeDone(&depth_done);
    while (!depth_done.empty()) {
      DepthJob job = std::move(depth_done.front());
      depth_done.pop_front();
      Reading commit;
      commit.kind = Reading::Kind::kDepthCommit;
      commit.stamp = job.image->stamp;
      if (recorder) recorder->Write(commit);
      if (auto why = service->CommitDepth(*job.image, &job.prepared)) monitor.Refused(in_depth, *why);
      service->TakeCycles(&taken);
      for (const predictor::CycleOutput& c : taken) Publish(c);
    }
  }

  // Hands one reading to the service (recording it first), publishing the cycles it completes.
  std::optional<Refusal> Deliver(const Reading& r, int input, const std::string& line) {
    if (r.kind == Reading::Kind::kDepth && depth_thread) {
      DeferDepth(r, input);
      return std::nullopt;
    }
    if (recorder) recorder->Write(r, line);
    const auto t0 = Clock::now();
    const std::optional<Refusal> why = predictor::Deliver(r, service.get());
    if (why) monitor.Refused(input, *why);
    service->TakeCycles(&taken);
    if (!taken.empty()) monitor.CycleTime(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (!latest_stamp || r.stamp > *latest_stamp) latest_stamp = r.stamp;
    for (const predictor::CycleOutput& c : taken) Publish(c);
    return why;
  }

  void Publish(const predictor::CycleOutput& c) {
    ++cycles;
    cycle_messages.Fill(*service, c);
    if (!contacts->Write(cycle_messages.contacts())) ++publish_failures;
    if (!c.surprises.empty() && !surprises->Write(cycle_messages.surprises())) ++publish_failures;
    if (!c.refined.empty() && !refined->Write(cycle_messages.refined())) ++publish_failures;
    latest_contacts = c.contacts;
    latest_cycle = c.stamp;
  }

  // A command's reading (tare, reset), stamped with the newest stamp delivered so far.
  void Command(Reading::Kind kind) {
    Reading r;
    r.kind = kind;
    r.stamp = latest_stamp.value_or(Timestamp());
    monitor.Received(in_commands);
    Deliver(r, in_commands, "");
  }

  template <class Request, class Response>
  static void Reply(Service<Request, Response>& s, const Request& q, bool success, const std::string& message) {
    Response reply{};
    reply.client_guid = q.client_guid;
    reply.sequence_number = q.sequence_number;
    reply.success = success;
    reply.message = dds::View(message);
    s.replies.Write(reply);
  }

  // Commands first, in the order they came: a tare then takes the next wrench delivered.
  void TakeCommands() {
    tare->requests.Take([&](const msg::TriggerRequest& q, const dds_sample_info_t&) {
      Command(Reading::Kind::kTare);
      Reply(*tare, q, true, "the next wrench is taken as the F/T bias; finger references captured");
    });
    reset->requests.Take([&](const msg::TriggerRequest& q, const dds_sample_info_t&) {
      Command(Reading::Kind::kReset);
      Reply(*reset, q, true, "fusion reset");
    });
    plug->requests.Take([&](const msg::PlugRequest& q, const dds_sample_info_t&) {
      Reading r;
      r.kind = Reading::Kind::kPlug;
      r.stamp = latest_stamp.value_or(Timestamp());
      r.source = dds::Text(q.source);
      r.settings_text = dds::Text(q.settings).empty() ? "{}" : dds::Text(q.settings);
      monitor.Received(in_commands);
      const auto why = Deliver(r, in_commands, "");
      Reply(*plug, q, !why, why ? "refused (" + std::string(NameOfEnum(why->kind)) + "): " + why->detail : "plugged " + r.source);
    });
    unplug->requests.Take([&](const msg::UnplugRequest& q, const dds_sample_info_t&) {
      Reading r;
      r.kind = Reading::Kind::kUnplug;
      r.stamp = latest_stamp.value_or(Timestamp());
      r.source = dds::Text(q.source);
      monitor.Received(in_commands);
      const auto why = Deliver(r, in_commands, "");
      Reply(*unplug, q, !why, why ? "refused (" + std::string(NameOfEnum(why->kind)) + "): " + why->detail : "unplugged " + r.source);
    });
  }

  // `all`: at shutdown, what is still held goes out too.
  void Poll(bool all = false) {
    CommitDepth();
    TakeCommands();
    TakeInputs();
    released.clear();
    if (all) reorder->ReleaseAll(&released);
    else reorder->Release(Clock::now(), &released);
    for (const TakenReading& t : released) {
      Deliver(t.reading, t.input, t.line);
      if (t.sent_ns > 0) {  // a wrench: its way from the robot's write to its contacts written
        const dds_time_t now = dds_time();
        monitor.WrenchLatency((t.taken_ns - t.sent_ns) / 1e3, (now - t.sent_ns) / 1e3);
      }
    }
  }

  int Run(const std::atomic<bool>& stop) {
    auto attach = [&](dds_entity_t c) { waitset->Attach(c); };
    attach(joint_states->condition());
    attach(wrench->condition());
    attach(tactile->condition());
    attach(depth->condition());
    attach(object_poses->condition());
    for (auto& peer : peers) attach(peer->reader.condition());
    for (auto& [object, reader] : object_pose) attach(reader.condition());
    attach(tare->requests.condition());
    attach(reset->requests.condition());
    attach(plug->requests.condition());
    attach(unplug->requests.condition());
    auto period = [](double hz) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz)); };
    const auto start = Clock::now();
    auto last_diagnostics = start;
    auto next_diagnostics = start + period(options.diagnostics_rate);
    auto next_markers = options.markers_rate > 0 ? start + period(options.markers_rate) : Clock::time_point::max();
    while (!stop.load()) {
      const auto now = Clock::now();
      auto next = std::min(next_diagnostics, next_markers);
      if (auto held = reorder->NextDeadline()) next = std::min(next, *held);
      const auto wait = std::clamp(next - now, Clock::duration::zero(), Clock::duration(std::chrono::milliseconds(20)));
      waitset->Wait(std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
      Poll();
      const auto after = Clock::now();
      for (const std::string& w : monitor.CheckSilence(std::chrono::duration<double>(after.time_since_epoch()).count()))
        *log << "contactfusion serve: " << w << std::endl;
      if (after >= next_markers) {
        marker_messages.Fill(*service, latest_contacts, latest_cycle.value_or(Timestamp()));
        markers->Write(marker_messages.markers());
        while (next_markers <= after) next_markers += period(options.markers_rate);
      }
      if (after >= next_diagnostics) {
        monitor.Report(*service, std::chrono::duration<double>(after - last_diagnostics).count(), latest_stamp.value_or(Timestamp()));
        diagnostics->Write(monitor.message());
        last_diagnostics = after;
        while (next_diagnostics <= after) next_diagnostics += period(options.diagnostics_rate);
      }
    }
    Poll(/*all=*/true);  // what arrived before the stop, and the images still being prepared
    while (depth_thread && !depth_thread->Idle()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      CommitDepth();
    }
    monitor.Report(*service, std::chrono::duration<double>(Clock::now() - last_diagnostics).count(), latest_stamp.value_or(Timestamp()));
    Summary();
    if (recorder && !recorder->Close()) {
      *log << "contactfusion serve: " << recorder->path() << ": cannot write the recording whole\n";
      return 1;
    }
    return 0;
  }

  void Summary() {
    *log << "contactfusion serve: " << cycles << " cycles published";
    const auto& us = monitor.all_cycle_us();
    if (us.count() > 0) *log << "; cycle time p50 " << us.Quantile(0.5) << " us, p99 " << us.Quantile(0.99) << " us";
    *log << '\n';
    const auto& taken = monitor.all_taken_us();
    const auto& published = monitor.all_published_us();
    if (taken.count() > 0)
      *log << "contactfusion serve: wrench written -> taken p50 " << taken.Quantile(0.5) << " us, p99 " << taken.Quantile(0.99)
           << " us; -> its contacts written p50 " << published.Quantile(0.5) << " us, p99 " << published.Quantile(0.99) << " us\n";
    for (const auto& t : monitor.totals())
      if (t.received > 0 || t.refused > 0)
        *log << "contactfusion serve:   " << t.name << ": " << t.received << " received, " << t.refused << " refused\n";
    for (const fusion::SourceStatus& st : service->Health())
      for (fusion::RejectReason r : fusion::kAllRejectReasons)
        if (st.rejected[r] > 0)
          *log << "contactfusion serve:   source " << st.name << ": " << st.rejected[r] << " rejected by the fusion ("
               << fusion::ReasonName(r) << ")\n";
    if (publish_failures > 0) *log << "contactfusion serve: " << publish_failures << " messages could not be published\n";
  }
};

PredictionServer::PredictionServer(const ServerOptions& options, std::ostream* log) : impl_(std::make_unique<Impl>(options, log)) {}
PredictionServer::~PredictionServer() = default;
int PredictionServer::Run(const std::atomic<bool>& stop) { return impl_->Run(stop); }
const std::vector<TopicInfo>& PredictionServer::topics() const { return impl_->topics; }

}  // namespace contactfusion::server
