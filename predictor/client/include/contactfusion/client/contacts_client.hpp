#pragma once
/// @file
/// What a controller links to use a running `contactfusion serve`: the contacts of every
/// fusion cycle delivered to a callback, and the tare and reset services. Depends on DDS only
/// (not on the fusion), so it adds little to a controller's build.
///
///   contactfusion::client::ContactsClient client({"/robot"});
///   client.OnContacts([](const contactfusion::client::Contacts& c) { ... });
///   client.WaitForServer(std::chrono::seconds(5));
///   client.Tare();

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contactfusion/dds/messages.hpp"

namespace contactfusion::dds {
class Participant;
}

namespace contactfusion::client {

using Vec3 = std::array<double, 3>;

/// One contact of a cycle (contactfusion_msgs/Contact).
struct Contact {
  std::uint64_t id{0};        ///< stable while the contact lasts
  std::string link;           ///< "" when no robot link is near
  Vec3 point_link{}, point_world{}, normal{};
  std::optional<Vec3> force;  ///< this contact's share of the measured force (N, world)
  double sigma{0}, confidence{0}, total_likelihood{0}, peak_likelihood{0};
  std::vector<std::string> sources;
  std::string object;         ///< "" for none
};

/// One cycle's contacts and the contacts made and broken in it.
struct Contacts {
  std::int64_t stamp_ns{0};
  std::string frame_id;
  std::vector<Contact> contacts;
  std::vector<std::pair<std::uint64_t, bool>> events;  ///< (id, made)
};

/// The message as plain C++ values.
Contacts FromMessage(const dds::msg::ContactArray& m);

struct ClientOptions {
  std::string ns{"/"};  ///< the server's namespace
  int domain{-1};       ///< DDS domain (< 0: CYCLONEDDS_URI's, else 0)
  std::string security_dir;  ///< DDS Security files of this participant ("" for none)
};

class ContactsClient {
 public:
  /// @throws std::invalid_argument for a bad namespace, dds::DdsError when DDS fails.
  explicit ContactsClient(const ClientOptions& options = {});
  /// On a participant of the caller's (it must outlive the client): a program that also
  /// publishes the robot's inputs makes its writers first and then the client on the same
  /// participant, so a successful `Reset` or `Tare` proves the server has discovered them
  /// all (see `WaitForServer`).
  ContactsClient(const dds::Participant& participant, const std::string& ns);
  ~ContactsClient();

  /// `callback` runs on the client's own thread for every cycle received, in order; replaces
  /// the previous one. It must return quickly (a slow one delays the next cycles). It runs
  /// until the client is destroyed: what it touches must outlive the client (as a class
  /// member, declare the client after it).
  void OnContacts(std::function<void(const Contacts&)> callback);

  struct Result {
    bool success{false};
    std::string message;  ///< the server's, or why there was no answer
  };
  /// The server's tare (the next wrench becomes the F/T bias) and reset; each waits up to
  /// `timeout` for the server's answer.
  Result Tare(std::chrono::milliseconds timeout = std::chrono::seconds(2));
  Result Reset(std::chrono::milliseconds timeout = std::chrono::seconds(2));
  /// Waits until a server publishes contacts and answers services; @return whether it does.
  /// This sees our side of the discovery only: the server may not yet know this client, so
  /// the first cycles can still miss it. A successful `Reset` or `Tare` afterwards proves it
  /// does (DDS announces one participant's endpoints in the order they were made, and the
  /// contacts reader is made before the services').
  bool WaitForServer(std::chrono::milliseconds timeout);
  /// Cycles received so far.
  std::uint64_t received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contactfusion::client
