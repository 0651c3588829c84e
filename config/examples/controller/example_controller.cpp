// What a controller does with a running `contactfusion serve`: wait for it, tare the F/T
// sensor while the arm is still, then watch the contacts of every cycle and stop a guarded
// move at the first confident contact. (The move itself is your controller's; here it is a
// flag.) Run: example_controller [--namespace /robot] [--domain N] [--seconds 30] [--confidence 0.8]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "contactfusion/client/contacts_client.hpp"

int main(int argc, char** argv) {
  double seconds = 30, min_confidence = 0.8;
  contactfusion::client::ClientOptions options;  // namespace, domain (-1: CYCLONEDDS_URI's), security folder
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--namespace")) options.ns = argv[i + 1];
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--domain")) options.domain = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--security")) options.security_dir = argv[i + 1];
    if (!std::strcmp(argv[i], "--confidence")) min_confidence = std::atof(argv[i + 1]);
  }
  contactfusion::client::ContactsClient client(options);
  std::atomic<bool> moving{true};
  std::atomic<int> stops{0};
  client.OnContacts([&](const contactfusion::client::Contacts& cycle) {
    for (const auto& c : cycle.contacts) {
      if (c.confidence < min_confidence || !moving) continue;
      moving = false;  // your controller: stop the guarded move here
      ++stops;
      std::printf("stop at %.3f s: contact %llu on %s at (%.3f, %.3f, %.3f) m, sigma %.1f mm, confidence %.2f, sources",
                  cycle.stamp_ns * 1e-9, static_cast<unsigned long long>(c.id), c.link.empty() ? "?" : c.link.c_str(),
                  c.point_world[0], c.point_world[1], c.point_world[2], 1e3 * c.sigma, c.confidence);
      for (const auto& s : c.sources) std::printf(" %s", s.c_str());
      std::printf("\n");
      std::fflush(stdout);
    }
    for (const auto& [id, made] : cycle.events)
      if (!made && !moving) moving = true;  // contact broken: the next move may start
  });
  if (!client.WaitForServer(std::chrono::milliseconds(static_cast<int>(seconds * 1000)))) {
    std::printf("no contactfusion server on namespace %s (start `contactfusion serve`)\n", options.ns.c_str());
    return 3;
  }
  const auto tare = client.Tare();
  std::printf("server found; tare: %s\n", tare.message.c_str());
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  std::printf("%llu cycles received, %d stops\n", static_cast<unsigned long long>(client.received()), stops.load());
  return 0;
}
