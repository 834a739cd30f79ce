#pragma once
// The real-time host: a node on the 1 kHz RealtimeLoop thread, its ports on DDS (Inbox /
// Outbox behind a PublisherThread, runtime/dds_bridge.hpp). The thread only calls
// node.cycle(); the main thread waits, prints the node's notices and stops everything in
// order when the node is finished or SIGINT/SIGTERM arrives.

#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "ready_file.hpp"
#include "runtime/dds_bridge.hpp"
#include "station_node.hpp"
#include "vehicle_node.hpp"

namespace teleop::service {

// The station's DDS side: Reference out; Feedback and VehicleState in.
class StationDds {
 public:
  explicit StationDds(const StationConfig& c);
  StationPorts ports() { return {&feedback_, &state_, &reference_}; }
  runtime::PublisherThread& publisher() { return publisher_; }
  SecurityPeers security() const;
  std::vector<StreamEnd> stream_ends() const;  // each stream's matched count, our side

 private:
  std::unique_ptr<transport::Participant> participant_;
  runtime::Doorbell bell_;
  runtime::Outbox<msgs::Reference> reference_;
  runtime::Inbox<msgs::Feedback, safety::FeedbackLimits> feedback_;
  runtime::Inbox<msgs::VehicleState, safety::StateLimits> state_;
  runtime::PublisherThread publisher_;
};

// The vehicle's DDS side: Reference in; Feedback and VehicleState out.
class VehicleDds {
 public:
  explicit VehicleDds(const VehicleConfig& c);
  VehiclePorts ports() { return {&reference_, &feedback_, &state_}; }
  runtime::PublisherThread& publisher() { return publisher_; }
  SecurityPeers security() const;
  std::vector<StreamEnd> stream_ends() const;  // each stream's matched count, our side

 private:
  std::unique_ptr<transport::Participant> participant_;
  runtime::Doorbell bell_;
  runtime::Outbox<msgs::Feedback> feedback_;
  runtime::Outbox<msgs::VehicleState> state_;
  runtime::Inbox<msgs::Reference, safety::ReferenceLimits> reference_;
  runtime::PublisherThread publisher_;
};

LoopSummary loop_summary(const runtime::LoopStats& s);
std::string this_thread_name();

// Runs `cycle` on the loop until `finished` or a stop signal; then `stop`, then the
// publisher's last flush. `poll` (if any) runs on the main thread every 20 ms meanwhile.
// Returns the loop's statistics.
LoopSummary run_loop(const runtime::RealtimeConfig& rt, runtime::PublisherThread& publisher,
                     const std::function<void(std::int64_t)>& cycle, const std::function<bool(std::int64_t)>& finished,
                     const std::function<std::string()>& notice, const std::function<void(std::int64_t)>& stop,
                     const std::function<void()>& poll = {});

template <class Node>
LoopSummary run_realtime(Node& node, runtime::PublisherThread& publisher, const std::function<void()>& poll = {}) {
  return run_loop(
      node.config().common.realtime, publisher, [&](std::int64_t t) { node.cycle(t); },
      [&](std::int64_t t) { return node.finished(t); }, [&] { return node.take_notice(); },
      [&](std::int64_t t) { node.stop(t); }, poll);
}

// A service: the node on its DDS side under the real-time host. Prints `banner(node)`, runs
// until the node is finished or a stop signal, then prints its exit summary (and writes it
// to --summary). Returns the exit code.
template <class Dds, class Node, class Config, class Device>
int run_service(const Config& config, std::unique_ptr<Device> device, const CommandLine& cli,
                const std::function<std::string(const Node&)>& banner) {
  // Threads inherit their creator's name: the vendor's and the node's (recorder, device)
  // are told apart in the cost breakdown (docs/cost.md); the main thread keeps the
  // process's name (ps, pgrep).
  const std::string process_name = this_thread_name();
  runtime::name_this_thread("dds-vendor");
  Dds dds(config);
  runtime::name_this_thread("node-aux");
  Node node(config, std::move(device), dds.ports());
  runtime::name_this_thread(process_name.c_str());
  std::printf("%s, %s\n", banner(node).c_str(),
              node.recording_status().empty() ? "recording off" : node.recording_status().c_str());
  std::fflush(stdout);
  std::unique_ptr<ReadyFile> ready;
  if (cli.ready) {
    ready = std::make_unique<ReadyFile>(*cli.ready, [&dds] { return dds.stream_ends(); });
    ready->update();  // the endpoints exist: the first version is the "up" signal
  }
  const double t0 = runtime::monotonic_ns() * 1e-9;
  const LoopSummary loop = run_realtime(node, dds.publisher(), [&] {
    if (!ready) return;
    try {
      ready->update();
    } catch (const std::exception& e) {  // e.g. its folder removed mid-run: the run goes on
      std::fprintf(stderr, "%s; the ready file is no longer kept\n", e.what());
      ready.reset();
    }
  });
  auto summary = node.summary(loop, runtime::monotonic_ns() * 1e-9 - t0);
  summary.security = dds.security();
  print(stdout, summary);
  if (cli.summary) write_yaml(*cli.summary, summary);
  return kExitOk;
}

}  // namespace teleop::service
