// fastdds_raw_pingpong: the raw Fast DDS round-trip floor our transport is compared against.
// Written straight on the Fast DDS API with the backend's loopback setup (UDPv4 on 127.0.0.1,
// unicast peers, no SHM, data sharing off) and the high-rate QoS (best effort, keep last 1,
// volatile). The pong side answers from on_data_available; the ping side waits on a condition
// variable signalled from on_data_available, exactly as Subscriber::wait does.
//
//   fastdds_raw_pingpong --role pong [--domain 140]
//   fastdds_raw_pingpong --role ping [--domain 140] [--mode paced|backtoback]
//                        [--seconds 10] [--warmup 2]
//
// Prints p50/p90/p99/p99.9/max round trip in microseconds over the measured window.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fastdds_loopback.hpp"
#include "stats/percentiles.hpp"
#include "teleop_msgsPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::atomic<bool> g_stop{false};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

template <class Q>
void high_rate(Q& q) {
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();
}

class WriterListener final : public fdds::DataWriterListener {};

// Pong: answer each ping from the listener thread.
class PongListener final : public fdds::DataReaderListener {
 public:
  fdds::DataWriter* writer = nullptr;
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      out_.header().sequence_number(in_.header().sequence_number());
      out_.header().stamp_ns(steady_ns());
      out_.echo_sequence(in_.header().sequence_number());
      out_.echo_stamp_ns(in_.header().stamp_ns());
      writer->write(&out_);
    }
  }

 private:
  teleop_msgs::Ping in_;
  teleop_msgs::Ping out_;
};

// Ping: the listener only signals, the main thread takes (as our Subscriber::wait + take).
class SignalListener final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    cv_.notify_one();
  }
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [this] { return pending_; });
    pending_ = false;
    return got;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

void usage() {
  std::fprintf(stderr,
               "usage: fastdds_raw_pingpong --role ping|pong [--domain N] "
               "[--mode paced|backtoback] [--seconds S] [--warmup S]\n");
}

// The pong side must have matched our ping writer too (its own view), or the first pings are
// dropped: probes (sequence 0, ignored by the measurement) every 20 ms until one is echoed,
// or `give_up` passes.
bool await_echo(fdds::DataWriter* writer, fdds::DataReader* reader, SignalListener& signal,
                std::chrono::steady_clock::time_point give_up) {
  teleop_msgs::Ping probe, in;
  fdds::SampleInfo info;
  while (!g_stop && std::chrono::steady_clock::now() < give_up) {
    writer->write(&probe);
    signal.wait(std::chrono::milliseconds(20));  // also the probe period
    while (reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::string role, mode = "paced";
  int domain = 140;
  double seconds = 10.0, warmup = 2.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      usage();
      return 2;
    }
    const std::string v = argv[++i];
    try {
      if (a == "--role") role = v;
      else if (a == "--mode") mode = v;
      else if (a == "--domain") domain = std::stoi(v);
      else if (a == "--seconds") seconds = std::stod(v);
      else if (a == "--warmup") warmup = std::stod(v);
      else {
        std::fprintf(stderr, "fastdds_raw_pingpong: unknown argument '%s'\n", a.c_str());
        usage();
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "fastdds_raw_pingpong: bad value '%s' for %s\n", v.c_str(), a.c_str());
      return 2;
    }
  }
  if ((role != "ping" && role != "pong") || (mode != "paced" && mode != "backtoback") ||
      domain < 0 || domain > 232 || seconds <= 0 || warmup < 0) {
    usage();
    return 2;
  }
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* participant = factory->create_participant(
      domain, teleop::transport::fastdds_test::loopback_participant_qos("raw_" + role), nullptr,
      fdds::StatusMask::none());
  if (!participant) {
    std::fprintf(stderr, "fastdds_raw_pingpong: cannot create participant\n");
    return 4;
  }
  fdds::TypeSupport type(new teleop_msgs::PingPubSubType());
  type.register_type(participant);
  auto* ping_topic = participant->create_topic("bench/raw/ping", type.get_type_name(),
                                               fdds::TOPIC_QOS_DEFAULT);
  auto* pong_topic = participant->create_topic("bench/raw/pong", type.get_type_name(),
                                               fdds::TOPIC_QOS_DEFAULT);
  auto* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT, nullptr,
                                            fdds::StatusMask::none());
  auto* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT, nullptr,
                                             fdds::StatusMask::none());
  fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
  high_rate(wq);
  fdds::DataReaderQos rq = sub->get_default_datareader_qos();
  high_rate(rq);
  WriterListener writer_listener;
  const bool is_ping = role == "ping";
  auto* writer = pub->create_datawriter(is_ping ? ping_topic : pong_topic, wq, &writer_listener,
                                        fdds::StatusMask::all());
  PongListener pong_listener;
  SignalListener signal_listener;
  pong_listener.writer = writer;
  fdds::DataReaderListener* listener =
      is_ping ? static_cast<fdds::DataReaderListener*>(&signal_listener) : &pong_listener;
  auto* reader = sub->create_datareader(is_ping ? pong_topic : ping_topic, rq, listener,
                                        fdds::StatusMask::all());
  if (!writer || !reader) {
    std::fprintf(stderr, "fastdds_raw_pingpong: cannot create writer/reader\n");
    return 4;
  }

  int status = 0;
  if (!is_ping) {
    std::printf("pong: answering on domain %d (Ctrl-C to stop)\n", domain);
    std::fflush(stdout);
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));  // poll interval: until SIGINT/SIGTERM
  } else {
    // Wait until both directions are matched.
    fdds::PublicationMatchedStatus pm;
    fdds::SubscriptionMatchedStatus sm;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    for (;;) {
      writer->get_publication_matched_status(pm);
      reader->get_subscription_matched_status(sm);
      if ((pm.current_count > 0 && sm.current_count > 0) || g_stop ||
          std::chrono::steady_clock::now() > give_up)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // poll interval of the bounded wait
    }
    if (pm.current_count == 0 || sm.current_count == 0 || !await_echo(writer, reader, signal_listener, give_up)) {
      std::fprintf(stderr, "fastdds_raw_pingpong: no pong matched (or answered) within 15 s\n");
      status = 3;
    } else {
      std::vector<double> rtt_us;
      rtt_us.reserve(static_cast<std::size_t>(seconds * 1000 * (mode == "paced" ? 1.2 : 20)));
      teleop_msgs::Ping out, in;
      fdds::SampleInfo info;
      std::uint64_t seq = 0, lost = 0, sent = 0;
      const auto start = std::chrono::steady_clock::now();
      const auto measure_from = start + std::chrono::duration<double>(warmup);
      const auto end = measure_from + std::chrono::duration<double>(seconds);
      auto next = start;
      while (!g_stop && std::chrono::steady_clock::now() < end) {
        if (mode == "paced") {
          next += std::chrono::milliseconds(1);
          std::this_thread::sleep_until(next);
        }
        const bool measuring = std::chrono::steady_clock::now() >= measure_from;
        ++seq;
        const std::int64_t t0 = steady_ns();
        out.header().sequence_number(seq);
        out.header().stamp_ns(t0);
        writer->write(&out);
        sent += measuring;
        bool answered = false;
        const auto wait_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
        while (!answered && std::chrono::steady_clock::now() < wait_end) {
          if (!signal_listener.wait(std::chrono::milliseconds(100))) break;
          while (reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data && in.echo_sequence() == seq) answered = true;
          }
        }
        const std::int64_t t1 = steady_ns();
        if (!measuring) continue;
        if (answered)
          rtt_us.push_back(static_cast<double>(t1 - t0) / 1000.0);
        else
          ++lost;
        // Paced like a fixed-rate control loop (and like teleop-linkcheck): a slot that has
        // already passed is skipped, never sent late back to back, which would turn a paced
        // run into a partly back-to-back one and flatter the floor.
        if (mode == "paced") {
          const auto now = std::chrono::steady_clock::now();
          while (next + std::chrono::milliseconds(1) < now) next += std::chrono::milliseconds(1);
        }
      }
      const teleop::stats::Summary s = teleop::stats::summarize(rtt_us);
      std::printf(
          "fastdds_raw_pingpong mode=%s window=%.1fs samples=%zu lost=%llu (of %llu)\n"
          "  rtt_us p50=%.1f p90=%.1f p99=%.1f p99.9=%.1f max=%.1f\n",
          mode.c_str(), seconds, s.count, static_cast<unsigned long long>(lost),
          static_cast<unsigned long long>(sent), s.p50, s.p90, s.p99, s.p999, s.max);
    }
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
