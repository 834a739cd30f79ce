#include "realtime_host.hpp"

#include <pthread.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace teleop::service {

StationDds::StationDds(const StationConfig& c)
    : participant_(transport::make_participant(c.common.dds)),
      reference_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::Reference>()), c.common.qos.reference, bell_,
                 c.link.for_stream<msgs::Reference>(), {c.link.release_priority}),
      feedback_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::Feedback>()), c.common.qos.feedback,
                c.common.run.vehicle_id, c.feedback_limits, c.receive_timing),
      state_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::VehicleState>()), c.common.qos.state,
             c.common.run.vehicle_id, c.state_limits, c.receive_timing),
      publisher_(bell_) {
  publisher_.add(reference_);
}

VehicleDds::VehicleDds(const VehicleConfig& c)
    : participant_(transport::make_participant(c.common.dds)),
      feedback_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::Feedback>()), c.common.qos.feedback, bell_,
                c.link.for_stream<msgs::Feedback>(), {c.link.release_priority}),
      state_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::VehicleState>()), c.common.qos.state, bell_,
             c.link.for_stream<msgs::VehicleState>(), {c.link.release_priority}),
      reference_(*participant_, transport::topic_name(c.common.run.vehicle_id, stream_name<msgs::Reference>()), c.common.qos.reference,
                 c.common.run.vehicle_id, c.reference_limits, c.receive_timing),
      publisher_(bell_) {
  publisher_.add(feedback_);
  publisher_.add(state_);
}

namespace {
SecurityPeers security_of(const transport::Participant& p) {
  const transport::PeerAuthentication a = p.peer_authentication();
  return {a.discovered, a.authenticated, a.failed};
}
}  // namespace

SecurityPeers StationDds::security() const { return security_of(*participant_); }
SecurityPeers VehicleDds::security() const { return security_of(*participant_); }

std::vector<StreamEnd> StationDds::stream_ends() const {
  return {{"reference", "writer", reference_.matched()},
          {"feedback", "reader", feedback_.events().matched.load()},
          {"vehicle_state", "reader", state_.events().matched.load()}};
}
std::vector<StreamEnd> VehicleDds::stream_ends() const {
  return {{"feedback", "writer", feedback_.matched()},
          {"vehicle_state", "writer", state_.matched()},
          {"reference", "reader", reference_.events().matched.load()}};
}

std::string this_thread_name() {
  char name[16] = {};
  pthread_getname_np(pthread_self(), name, sizeof name);
  return name;
}

LoopSummary loop_summary(const runtime::LoopStats& s) {
  LoopSummary l;
  l.cycles = s.cycles;
  l.overruns = s.overruns;
  l.missed = s.missed_cycles;
  l.period_jitter_us = quantiles_of(s.period_jitter_us);
  l.wake_late_us = quantiles_of(s.wake_lateness_us);
  l.step_us = quantiles_of(s.step_duration_us);
  return l;
}

LoopSummary run_loop(const runtime::RealtimeConfig& rt, runtime::PublisherThread& publisher,
                     const std::function<void(std::int64_t)>& cycle, const std::function<bool(std::int64_t)>& finished,
                     const std::function<std::string()>& notice, const std::function<void(std::int64_t)>& stop,
                     const std::function<void()>& poll) {
  runtime::RealtimeLoop loop(rt);
  std::atomic<bool> done{false};
  publisher.start();
  loop.start([&](const runtime::Tick& tick) {
    cycle(tick.now_ns);
    if (finished(tick.now_ns)) done.store(true, std::memory_order_relaxed);
  });
  // 50 wake-ups a second (was 200): notices and stop requests are for people and
  // supervisors; this thread costs 0.11-0.19 % of a core (docs/cost.md).
  while (!done.load() && !stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (const std::string line = notice(); !line.empty()) std::printf("%s\n", line.c_str()), std::fflush(stdout);
    if (poll) poll();
  }
  loop.stop();
  stop(runtime::monotonic_ns());  // the loop thread has stopped: this thread is the node's now
  publisher.stop();               // its last flush sends what stop() offered
  return loop_summary(loop.stats());
}

}  // namespace teleop::service
