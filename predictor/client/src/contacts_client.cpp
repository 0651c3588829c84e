#include "contactfusion/client/contacts_client.hpp"

#include <atomic>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>

#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/ros_names.hpp"

namespace contactfusion::client {
namespace {

namespace msg = dds::msg;
using Clock = std::chrono::steady_clock;
Vec3 V(const geometry_msgs_msg_dds__Point_& p) { return {p.x, p.y, p.z}; }
Vec3 V(const geometry_msgs_msg_dds__Vector3_& p) { return {p.x, p.y, p.z}; }

// A ROS 2 service client on rmw_cyclonedds's two topics; replies are told apart by the
// client id and sequence number they echo.
struct TriggerClient {
  dds::Writer<msg::TriggerRequest> requests;
  dds::Reader<msg::TriggerResponse> replies;
  std::uint64_t guid{0};
  std::int64_t sequence{0};
  std::mutex mutex;

  TriggerClient(const dds::Participant& p, const std::string& ros_name)
      : requests(p, msg::Descriptor<msg::TriggerRequest>(), dds::RequestTopicName(ros_name), dds::kReliableQos),
        replies(p, msg::Descriptor<msg::TriggerResponse>(), dds::ReplyTopicName(ros_name), dds::kReliableQos) {
    // As rmw_cyclonedds: the last 8 bytes of the request writer's GUID.
    dds_guid_t g;
    dds::Check(dds_get_guid(requests.get(), &g), "guid of the request writer on '" + requests.name() + "'");
    std::memcpy(&guid, g.v + 8, 8);
  }

  ContactsClient::Result Call(std::chrono::milliseconds timeout) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto deadline = Clock::now() + timeout;
    while (requests.Matched() == 0 || replies.Matched() == 0) {
      if (Clock::now() >= deadline) return {false, "no server answers on " + requests.name()};
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    msg::TriggerRequest q{};
    q.client_guid = guid;
    q.sequence_number = ++sequence;
    if (!requests.Write(q)) return {false, "could not send the request on " + requests.name()};
    while (Clock::now() < deadline) {
      std::optional<ContactsClient::Result> result;
      replies.Take([&](const msg::TriggerResponse& r, const dds_sample_info_t&) {
        if (r.client_guid == guid && r.sequence_number == q.sequence_number) result = ContactsClient::Result{r.success, dds::Text(r.message)};
      });
      if (result) return *result;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return {false, "no answer on " + replies.name() + " within " + std::to_string(timeout.count()) + " ms"};
  }
};

}  // namespace

Contacts FromMessage(const msg::ContactArray& m) {
  Contacts out;
  out.stamp_ns = msg::NsFromTime(m.header.stamp);
  out.frame_id = dds::Text(m.header.frame_id);
  for (std::uint32_t i = 0; i < m.contacts._length; ++i) {
    const msg::Contact& c = m.contacts._buffer[i];
    Contact x;
    x.id = c.id;
    x.link = dds::Text(c.link);
    x.point_link = V(c.point_link);
    x.point_world = V(c.point_world);
    x.normal = V(c.normal);
    if (c.has_force) x.force = V(c.force);
    x.sigma = c.sigma;
    x.confidence = c.confidence;
    x.total_likelihood = c.total_likelihood;
    x.peak_likelihood = c.peak_likelihood;
    for (std::uint32_t s = 0; s < c.sources._length; ++s) x.sources.push_back(dds::Text(c.sources._buffer[s]));
    x.object = dds::Text(c.object_name);
    out.contacts.push_back(std::move(x));
  }
  for (std::uint32_t i = 0; i < m.events._length; ++i) out.events.emplace_back(m.events._buffer[i].id, m.events._buffer[i].kind == 0);
  return out;
}

struct ContactsClient::Impl {
  std::optional<dds::Participant> own;  // none: on the caller's
  const dds::Participant& participant;
  std::string ns;
  dds::Reader<msg::ContactArray> contacts;
  TriggerClient tare, reset;
  dds::WaitSet waitset;
  std::mutex callback_mutex;
  std::function<void(const Contacts&)> callback;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> received{0};
  std::thread thread;

  explicit Impl(const ClientOptions& o) : Impl(std::make_optional<dds::Participant>(o.domain, o.security_dir), nullptr, o.ns) {}
  Impl(std::optional<dds::Participant>&& p, const dds::Participant* theirs, const std::string& name)
      : own(std::move(p)),
        participant(theirs != nullptr ? *theirs : *own),
        ns(dds::NormalizeNamespace(name)),
        contacts(participant, msg::Descriptor<msg::ContactArray>(), dds::TopicName(dds::ResolveName(ns, "contacts")), dds::kCyclesQos),
        tare(participant, dds::ResolveName(ns, "tare")),
        reset(participant, dds::ResolveName(ns, "reset")),
        waitset(participant) {
    waitset.Attach(contacts.condition());
    thread = std::thread([this] {
      while (!stop.load()) {
        waitset.Wait(DDS_MSECS(50));
        contacts.Take([&](const msg::ContactArray& m, const dds_sample_info_t&) {
          ++received;
          std::lock_guard<std::mutex> lock(callback_mutex);
          if (callback) callback(FromMessage(m));
        });
      }
    });
  }
  ~Impl() {
    stop = true;
    waitset.Wake();
    thread.join();
  }
};

ContactsClient::ContactsClient(const ClientOptions& options) : impl_(std::make_unique<Impl>(options)) {}
ContactsClient::ContactsClient(const dds::Participant& participant, const std::string& ns)
    : impl_(std::make_unique<Impl>(std::nullopt, &participant, ns)) {}
ContactsClient::~ContactsClient() = default;

void ContactsClient::OnContacts(std::function<void(const Contacts&)> callback) {
  std::lock_guard<std::mutex> lock(impl_->callback_mutex);
  impl_->callback = std::move(callback);
}
ContactsClient::Result ContactsClient::Tare(std::chrono::milliseconds timeout) { return impl_->tare.Call(timeout); }
ContactsClient::Result ContactsClient::Reset(std::chrono::milliseconds timeout) { return impl_->reset.Call(timeout); }
std::uint64_t ContactsClient::received() const { return impl_->received.load(); }

bool ContactsClient::WaitForServer(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (impl_->contacts.Matched() == 0 || impl_->tare.requests.Matched() == 0 || impl_->reset.requests.Matched() == 0) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace contactfusion::client
