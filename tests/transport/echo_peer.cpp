// A second participant for the two-process transport tests: subscribes to every message type
// on "rt/<type>" and publishes each sample back unchanged on "rt/<type>/echo".
//   transport_echo_peer --vendor cyclonedds --domain 201 [--seconds 30]
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "transport/transport.hpp"

using namespace teleop;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

template <class T>
struct Echo {
  std::unique_ptr<transport::Subscriber<T>> sub;
  std::unique_ptr<transport::Publisher<T>> pub;
  Echo(transport::Participant& p, const transport::Qos& q) {
    const std::string topic = "rt/" + std::string(msgs::MessageTraits<T>::kShortName);
    pub = p.create_publisher<T>(topic + "/echo", q);
    sub = p.create_subscriber<T>(topic, q);
  }
  int pump() {
    int n = 0;
    T sample;
    while (sub->take(sample)) {
      pub->publish(sample);
      ++n;
    }
    return n;
  }
};
}  // namespace

int main(int argc, char** argv) {
  transport::ParticipantConfig config;
  config.loopback_only = true;
  config.name = "echo_peer";
  double seconds = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--vendor") config.vendor = transport::vendor_from_string(value);
    else if (key == "--domain") config.domain_id = static_cast<std::uint32_t>(std::stoul(value));
    else if (key == "--seconds") seconds = std::stod(value);
    else {
      std::fprintf(stderr, "echo_peer: unknown argument %s\n", key.c_str());
      return 2;
    }
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  try {
    auto participant = transport::make_participant(config);
    transport::Qos q = transport::state_qos();
    q.depth = 16;
    Echo<msgs::Reference> ref(*participant, q);
    Echo<msgs::Feedback> fb(*participant, q);
    Echo<msgs::VehicleState> st(*participant, q);
    Echo<msgs::Ping> ping(*participant, q);
    std::printf("echo_peer: ready (%s, domain %u)\n", transport::to_string(config.vendor).c_str(),
                config.domain_id);
    std::fflush(stdout);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::duration<double>(seconds));
    long echoed = 0;
    while (!g_stop && std::chrono::steady_clock::now() < until) {
      echoed += ref.pump() + fb.pump() + st.pump() + ping.pump();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::printf("echo_peer: echoed %ld samples\n", echoed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "echo_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
