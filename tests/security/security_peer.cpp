// security_peer: a participant that tries to command vehicle <id> and to read its state, for
// the DDS Security tests. It is what an intruder would run: with no security, with an
// identity from another CA, or with a valid identity that lacks the grant to publish
// References; with the station's own credentials it is the positive control.
//
//   security_peer --config peer.yaml --vehicle-id 1 --duration 4 --marker 5 [--summary FILE]
//
// peer.yaml holds a `dds:` section (the services' format, common/config/dds_config.hpp).
// Every Reference it publishes is a valid hold reference with anchor_id = --marker, so the
// vehicle's log tells which peer (if any) got a sample through. Prints, then exits:
//   peer: participant refused: <why>        exit 3
//   peer: reference writer refused: <why>   exit 4
//   peer: reference matched_max=N published=M
//   peer: state matched_max=N received=M
//   peer: authentication discovered=N authenticated=M failed=K   exit 0
// --summary FILE writes the exit-0 figures as YAML for the tests (reference_matched_max,
// published, state_matched_max, received; state_matched_max -1 if the reader was refused).
// A peer that fails DDS Security authentication is also reported as it happens, on stderr
// ("transport: warning: peer '...' ... not authenticated", Fast DDS only).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "config/dds_config.hpp"
#include "transport/transport.hpp"

using namespace teleop;
using namespace std::chrono_literals;

namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int usage() {
  std::fputs("usage: security_peer --config FILE --vehicle-id N --duration S --marker M\n", stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  std::uint32_t vehicle_id = 1, marker = 0;
  std::string summary_path;
  double duration_s = 3.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--config")
      config_path = value;
    else if (key == "--vehicle-id")
      vehicle_id = static_cast<std::uint32_t>(std::stoul(value));
    else if (key == "--duration")
      duration_s = std::stod(value);
    else if (key == "--marker")
      marker = static_cast<std::uint32_t>(std::stoul(value));
    else if (key == "--summary")
      summary_path = value;
    else
      return usage();
  }
  if (config_path.empty() || argc % 2 == 0) return usage();

  transport::ParticipantConfig pc;
  try {
    const auto root = config::Map::load_file(config_path);
    pc = config::load_participant(root.child("dds"));
    root.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer: bad config: %s\n", e.what());
    return 2;
  }

  std::unique_ptr<transport::Participant> participant;
  try {
    participant = transport::make_participant(pc);
  } catch (const std::exception& e) {
    std::printf("peer: participant refused: %s\n", e.what());
    return 3;
  }

  // The reader first: a peer refused the writer may still try to eavesdrop.
  std::atomic<std::uint64_t> states{0};
  std::unique_ptr<transport::Subscriber<msgs::VehicleState>> state_sub;
  std::string state_refusal;
  try {
    auto qos = transport::state_qos();
    qos.reliability = transport::Reliability::kBestEffort;  // matches any writer
    state_sub = participant->create_subscriber<msgs::VehicleState>(
        transport::topic_name(vehicle_id, "vehicle_state"), qos);
  } catch (const std::exception& e) {
    state_refusal = e.what();
  }

  std::unique_ptr<transport::Publisher<msgs::Reference>> ref_pub;
  try {
    ref_pub = participant->create_publisher<msgs::Reference>(
        transport::topic_name(vehicle_id, "reference"), transport::high_rate_qos());
  } catch (const std::exception& e) {
    std::printf("peer: reference writer refused: %s\n", e.what());
    if (!state_refusal.empty()) std::printf("peer: state reader refused: %s\n", state_refusal.c_str());
    std::fflush(stdout);
    return 4;
  }

  msgs::Reference ref;
  ref.header.vehicle_id = vehicle_id;
  ref.mode = msgs::Mode::kHold;
  ref.anchor_id = marker;
  ref.p_WSref = {0.0, 0.0, 1.5};
  std::int32_t ref_matched_max = 0, state_matched_max = 0;
  std::uint64_t published = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  auto next = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end) {
    ++ref.header.sequence_number;
    ref.header.stamp_ns = steady_ns();
    if (ref_pub->publish(ref)) ++published;
    ref_matched_max = std::max(ref_matched_max, ref_pub->matched_count());
    if (state_sub) {
      msgs::VehicleState s;
      while (state_sub->take(s)) states.fetch_add(1);
      state_matched_max = std::max(state_matched_max, state_sub->matched_count());
    }
    next += 5ms;  // 200 Hz: plenty to be noticed, light on a 2-core machine
    std::this_thread::sleep_until(next);
  }
  std::printf("peer: reference matched_max=%d published=%llu\n", ref_matched_max,
              static_cast<unsigned long long>(published));
  if (state_sub)
    std::printf("peer: state matched_max=%d received=%llu\n", state_matched_max,
                static_cast<unsigned long long>(states.load()));
  else
    std::printf("peer: state reader refused: %s\n", state_refusal.c_str());
  const auto auth = participant->peer_authentication();
  std::printf("peer: authentication discovered=%d authenticated=%d failed=%d\n", auth.discovered,
              auth.authenticated, auth.failed);
  std::fflush(stdout);
  if (!summary_path.empty()) {
    std::FILE* f = std::fopen(summary_path.c_str(), "w");
    if (!f) return 1;
    std::fprintf(f, "reference_matched_max: %d\npublished: %llu\nstate_matched_max: %d\nreceived: %llu\n",
                 ref_matched_max, static_cast<unsigned long long>(published), state_sub ? state_matched_max : -1,
                 static_cast<unsigned long long>(states.load()));
    if (std::fclose(f) != 0) return 1;
  }
  return 0;
}
