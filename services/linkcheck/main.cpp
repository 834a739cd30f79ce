// teleop-linkcheck: round-trip time through our transport between two machines (or two
// processes), paced at a fixed rate or back-to-back. Run the pong side first:
//
//   machine B:  teleop-linkcheck --role pong --vendor cyclonedds --domain 7
//   machine A:  teleop-linkcheck --role ping --vendor fastdds --domain 7 --mode paced
//
// The ping side prints RTT percentiles in microseconds (and a CSV of samples with --csv).
// RTT is measured on the pinger's own steady clock: no clock synchronisation is needed.
//
// On a secure domain give each side its service's config (`--config`, only its `dds:`
// section is read, security included): the station's identity pings, the vehicle's answers
// (deploy/security/make_security.sh grants station-<id> teleop/v<id>/ping and vehicle-<id>
// teleop/v<id>/pong), with --id <id>.
#include <signal.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config/dds_config.hpp"
#include "runtime/process_signals.hpp"
#include "stats/percentiles.hpp"
#include "transport/transport.hpp"

using namespace teleop;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000LL), static_cast<long>(t % 1'000'000'000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

struct Options {
  std::string role;
  std::string mode = "paced";  // paced | flood
  transport::ParticipantConfig dds;
  double rate_hz = 1000;
  double duration_s = 10;
  double warmup_s = 2;
  std::uint32_t vehicle_id = 0;
  std::string csv;
  std::string label;
  // How the ping side waits for the pong: on Subscriber::wait (the condition variable the
  // vendor's listener thread signals, as the services' DDS threads do), or by spinning on
  // take() (no thread hop, one core busy) to measure what that hop costs.
  std::string wait = "condvar";  // condvar | spin
  // Paced, when the pinger wakes up late (descheduled): skip the missed 1 ms slots (a fixed-
  // rate loop), or catch up like fastdds_raw_pingpong: wait for the pong in flight, then send
  // the missed pings one after the other -- those go out right after a pong, on a hot path,
  // and come back faster than a ping after a sleep.
  std::string late = "skip";  // skip | catchup
};

const char* kUsage = R"(usage: teleop-linkcheck --role ping|pong [options]
  --config FILE                        take the participant from FILE's dds: section (a
                                       service config; security included); the options
                                       below override it
  --vendor fastdds|cyclonedds|inproc   DDS vendor of this side (default fastdds)
  --domain N                           DDS domain id (default 0)
  --loopback                           loopback-only profile (127.0.0.1, unicast discovery)
  --peers a,b,...                      unicast discovery peers (two machines)
  --interfaces a,b,...                 only these interfaces (addresses or names)
  --mode paced|flood                   ping: fixed rate, or next ping when the pong is back
  --rate HZ                            paced rate (default 1000)
  --duration S                         measured seconds after warm-up (default 10)
  --warmup S                           discarded seconds first (default 2)
  --id N                               topic namespace (default 0: teleop/v0/ping)
  --csv FILE                           write every RTT sample [us]
  --label TEXT                         prefix of the result line
  --wait condvar|spin                  ping: wait on Subscriber::wait (default), or spin
                                       on take() to measure the listener->waiter hop
  --late skip|catchup                  paced ping woken late: skip missed slots (default),
                                       or send them after the pong in flight (as the raw
                                       Fast DDS ping-pong does)
exit codes: 0 ok, 1 no pong received / runtime failure, 2 bad arguments
)";

void split_list(const std::string& csv, std::vector<std::string>& out) {
  std::stringstream ss(csv);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw std::invalid_argument("empty entry in list '" + csv + "'");
    out.push_back(item);
  }
}

bool parse(int argc, char** argv, Options& o) {
  o.dds.name = "linkcheck";
  // The config file first, whatever its position, so that the other options override it.
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) != "--config") continue;
    const config::Map root = config::Map::load_file(argv[i + 1]);
    o.dds = config::load_participant(root.child("dds"));  // only dds: is ours to read
    o.dds.name = "linkcheck";
  }
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
      return argv[++i];
    };
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (k == "--config") value();  // read above
    else if (k == "--role") o.role = value();
    else if (k == "--vendor") o.dds.vendor = transport::vendor_from_string(value());
    else if (k == "--domain") o.dds.domain_id = static_cast<std::uint32_t>(std::stoul(value()));
    else if (k == "--loopback") o.dds.loopback_only = true;
    else if (k == "--peers") split_list(value(), o.dds.peers);
    else if (k == "--interfaces") split_list(value(), o.dds.interfaces);
    else if (k == "--wait") o.wait = value();
    else if (k == "--late") o.late = value();
    else if (k == "--mode") o.mode = value();
    else if (k == "--rate") o.rate_hz = std::stod(value());
    else if (k == "--duration") o.duration_s = std::stod(value());
    else if (k == "--warmup") o.warmup_s = std::stod(value());
    else if (k == "--id") o.vehicle_id = static_cast<std::uint32_t>(std::stoul(value()));
    else if (k == "--csv") o.csv = value();
    else if (k == "--label") o.label = value();
    else throw std::invalid_argument("unknown argument '" + k + "'");
  }
  if (o.role != "ping" && o.role != "pong")
    throw std::invalid_argument("--role must be ping or pong");
  if (o.mode != "paced" && o.mode != "flood")
    throw std::invalid_argument("--mode must be paced or flood");
  if (o.wait != "condvar" && o.wait != "spin")
    throw std::invalid_argument("--wait must be condvar or spin");
  if (o.late != "skip" && o.late != "catchup")
    throw std::invalid_argument("--late must be skip or catchup");
  if (!(o.rate_hz > 0)) throw std::invalid_argument("--rate must be > 0");
  return true;
}

transport::Qos ping_qos() {
  transport::Qos q = transport::high_rate_qos();
  q.deadline.reset();  // idle periods between runs are not an error here
  return q;
}

int run_pong(const Options& o) {
  auto participant = transport::make_participant(o.dds);
  auto pub = participant->create_publisher<msgs::Ping>(transport::topic_name(o.vehicle_id, "pong"),
                                                       ping_qos());
  // Answer from the vendor's listener thread, as a raw ping-pong would: no extra thread hop.
  std::mutex m;
  transport::Subscriber<msgs::Ping>* sub_ptr = nullptr;
  std::uint64_t seq = 0;
  auto handler = [&](const transport::Event& e) {
    if (e.kind != transport::EventKind::kDataAvailable) return;
    std::lock_guard<std::mutex> lock(m);
    if (!sub_ptr) return;
    msgs::Ping in;
    while (sub_ptr->take(in)) {
      msgs::Ping out;
      out.header = {o.vehicle_id, ++seq, now_ns()};
      out.echo_sequence = in.header.sequence_number;
      out.echo_stamp_ns = in.header.stamp_ns;
      pub->publish(out);
    }
  };
  auto sub = participant->create_subscriber<msgs::Ping>(
      transport::topic_name(o.vehicle_id, "ping"), ping_qos(), handler);
  {
    std::lock_guard<std::mutex> lock(m);
    sub_ptr = sub.get();
  }
  std::printf("linkcheck pong: ready (%s, domain %u)\n", transport::to_string(o.dds.vendor).c_str(),
              o.dds.domain_id);
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(50ms);
  {
    std::lock_guard<std::mutex> lock(m);
    sub_ptr = nullptr;
  }
  std::printf("linkcheck pong: answered %llu pings\n", static_cast<unsigned long long>(seq));
  return 0;
}

int run_ping(const Options& o) {
  auto participant = transport::make_participant(o.dds);
  auto pub = participant->create_publisher<msgs::Ping>(transport::topic_name(o.vehicle_id, "ping"),
                                                       ping_qos());
  auto sub = participant->create_subscriber<msgs::Ping>(
      transport::topic_name(o.vehicle_id, "pong"), ping_qos());

  // Wait for the pong side in both directions.
  const auto match_until = std::chrono::steady_clock::now() + 30s;
  while ((pub->matched_count() < 1 || sub->matched_count() < 1) && !g_stop) {
    if (std::chrono::steady_clock::now() > match_until) {
      std::fprintf(stderr, "linkcheck ping: no pong side matched within 30 s\n");
      return 1;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);  // let the reverse path settle

  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>((o.duration_s + 1) * std::max(o.rate_hz, 20000.0)));
  const std::int64_t t0 = now_ns();
  const std::int64_t t_measure = t0 + static_cast<std::int64_t>(o.warmup_s * 1e9);
  const std::int64_t t_end = t_measure + static_cast<std::int64_t>(o.duration_s * 1e9);
  const std::int64_t period = static_cast<std::int64_t>(1e9 / o.rate_hz);
  std::uint64_t seq = 0, sent = 0, received = 0, skipped = 0;
  auto drain = [&] {
    msgs::Ping in;
    while (sub->take(in)) {
      const std::int64_t t = now_ns();
      ++received;
      if (in.echo_stamp_ns >= t_measure) rtt_us.push_back((t - in.echo_stamp_ns) * 1e-3);
    }
  };
  auto send = [&] {
    msgs::Ping p;
    p.header = {o.vehicle_id, ++seq, now_ns()};
    pub->publish(p);
    ++sent;
  };

  const bool spin = o.wait == "spin";
  const bool catchup = o.late == "catchup";
  if (o.mode == "paced") {
    std::int64_t next = now_ns();
    while (!g_stop && next < t_end) {
      send();
      next += period;
      // Collect pongs until the next send time.
      while (!g_stop) {
        drain();
        const std::int64_t left = next - now_ns();
        if (left <= 0) break;
        if (spin) continue;
        // Nothing outstanding: sleep to the next slot in one go (a timed wait that times out
        // would be one more wake-up per period, as the raw ping-pong does not have).
        if (received >= sent) {
          sleep_until_ns(next);
          continue;
        }
        if (left > 200'000) {
          sub->wait(std::chrono::nanoseconds(left - 100'000));
        } else {
          sleep_until_ns(next);
        }
      }
      // Woken late (descheduled on a loaded machine): skip the missed slots rather than
      // send them in a burst, which would measure queueing behind our own pings and lose
      // them to KEEP_LAST 1 at the pong side, not the link.
      if (catchup) {
        const std::int64_t give_up = now_ns() + 100'000'000;
        while (received < sent && now_ns() < give_up && !g_stop) {
          if (!spin) sub->wait(10ms);
          drain();
        }
        if (now_ns() > next + 50'000'000) next = now_ns();  // as the raw ping-pong
        continue;
      }
      const std::int64_t late = now_ns() - next;
      if (late >= period) {
        skipped += static_cast<std::uint64_t>(late / period);
        next += (late / period) * period;
      }
    }
    const std::int64_t grace = now_ns() + 200'000'000;
    while (now_ns() < grace && received < sent) {
      sub->wait(10ms);
      drain();
    }
  } else {
    while (!g_stop && now_ns() < t_end) {
      const std::uint64_t before = received;
      send();
      const std::int64_t give_up = now_ns() + 100'000'000;  // a lost ping must not stall us
      while (received == before && now_ns() < give_up && !g_stop) {
        if (!spin) sub->wait(50ms);
        drain();
      }
    }
  }

  const auto s = stats::summarize(rtt_us);
  const double lost = sent ? 100.0 * static_cast<double>(sent - std::min(sent, received)) /
                                 static_cast<double>(sent)
                           : 0.0;
  std::printf("%s%s %s%s rtt_us %s lost=%.2f%% sent=%llu skipped_slots=%llu\n",
              o.label.empty() ? "" : (o.label + " ").c_str(),
              transport::to_string(o.dds.vendor).c_str(), o.mode.c_str(), spin ? " spin" : "",
              stats::to_string(s).c_str(), lost, static_cast<unsigned long long>(sent),
              static_cast<unsigned long long>(skipped));
  std::printf("RESULT p50=%.1f p90=%.1f p99=%.1f p999=%.1f n=%zu\n", s.p50, s.p90, s.p99, s.p999,
              s.count);
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    out << "rtt_us\n";
    for (double v : rtt_us) out << v << "\n";
  }
  return s.count > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  teleop::runtime::ignore_sigpipe();
  Options o;
  try {
    parse(argc, argv, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-linkcheck: %s\n%s", e.what(), kUsage);
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  try {
    return o.role == "pong" ? run_pong(o) : run_ping(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-linkcheck: %s\n", e.what());
    return 1;
  }
}
