// teleop-linkcheck: round-trip time through our transport between two machines (or two
// processes), paced at a fixed rate or back-to-back. Run the pong side first:
//
//   vehicle machine:  teleop-linkcheck --config deploy/config/vehicle.yaml    (answers: pong)
//   station machine:  teleop-linkcheck --config deploy/config/station.yaml    (pings)
//   or explicitly:    teleop-linkcheck --role pong --vendor cyclonedds --domain 7
//                     teleop-linkcheck --role ping --vendor fastdds --domain 7 --mode paced
//
// The ping side prints RTT percentiles in microseconds (and a CSV of samples with --csv).
// RTT is measured on the pinger's own steady clock: no clock synchronisation is needed. After
// the last ping it waits for the pongs still in flight (up to 1.5 x the largest round trip
// seen + 0.2 s), so `lost` counts pings never answered, not pings answered late; the pings
// outstanding when the last one left are reported apart (`in_flight_at_end`).
//
// A service config (`--config`, repeatable, later files override) gives the participant (its
// `dds:` section, security included), the role (a station's config pings, a vehicle's
// answers: the station's identity is granted teleop/v<id>/ping by
// deploy/security/make_security.sh, the vehicle's teleop/v<id>/pong) and the topic id
// (`station.vehicle_id` / `vehicle.vehicle_id`); options override it. `link.impair.ping` /
// `link.impair.pong` in a config impair this side's outgoing stream (common/link/README.md).
#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common_fields.hpp"
#include "config/dds_config.hpp"
#include "link/impaired_publisher.hpp"
#include "link_config.hpp"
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
  std::string summary;  // --summary FILE.yaml: the typed result (tests read it)
  double max_rtt_s = 30;  // how long to wait for the first pong of the final wait (no RTT seen)
  link::ImpairmentConfig impair;  // this side's outgoing stream (ping or pong)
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

void split_list(const std::string& csv, std::vector<std::string>& out) {
  std::stringstream ss(csv);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw std::invalid_argument("empty entry in list '" + csv + "'");
    out.push_back(item);
  }
}

// The --config files, layered: participant (on `domain` when --domain is given, so the rules
// that depend on the domain see the final one), impairment of `stream`, and the role and id
// the service config implies ("" / unchanged when it is neither a station's nor a vehicle's).
void apply_configs(const std::vector<std::string>& paths, std::optional<std::uint32_t> domain, Options& o,
                   std::string& config_role) {
  const config::Map root = config::Map::load_files(paths);
  if (const auto dds = root.optional_child("dds")) o.dds = config::load_participant(*dds, domain);
  o.dds.name = "linkcheck";
  const auto station = root.optional_child("station");
  const auto vehicle = root.optional_child("vehicle");
  if (station && vehicle)
    throw std::invalid_argument("--config: both 'station' and 'vehicle' sections; give one side's config");
  if (station || vehicle) {
    config_role = station ? "ping" : "pong";
    const config::Map& side = station ? *station : *vehicle;
    service::RunConfig run;  // the key of the pair's id, from the services' parameter list
    const std::string id_key = config::paths_of("", [&](auto& v) { service::fields(v, run); }).at(&run.vehicle_id);
    if (side.has(id_key)) o.vehicle_id = side.required<std::uint32_t>(id_key);
  }
  o.impair = service::load_link(root, {"ping", "pong"}).for_stream(config_role.empty() ? "ping" : config_role);
}

// The options as CLI11 fills them; applied over the configs' values when given.
struct Given {
  std::vector<std::string> configs;
  std::string role, vendor, peers, interfaces;
  std::uint32_t domain = 0, id = 0;
  Options o;  // the options that have no config key: their defaults are Options' own
};

const char* kWhat =
    "Round-trip time through the transport between two machines (or two processes). Run the pong\n"
    "side first. A service config gives the participant (its dds: section, security included), the\n"
    "role (a station's config pings, a vehicle's answers) and the topic id; options override it.";

std::unique_ptr<CLI::App> make_app(Given& g) {
  auto app = std::make_unique<CLI::App>(kWhat, "teleop-linkcheck");
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // given twice: the last wins
  Options& o = g.o;
  app->add_option("--config", g.configs,
                  "a service config (repeatable, later files override): its dds: section is the participant; a "
                  "station's config pings, a vehicle's answers, on its vehicle_id's topics; link.impair.ping|pong "
                  "impairs this side's stream")
      ->type_name("FILE")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app->add_option("--role", g.role, "override the role the config implies")->check(CLI::IsMember({"ping", "pong"}));
  app->add_option("--vendor", g.vendor, "DDS vendor of this side (default fastdds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "inproc"}));
  app->add_option("--domain", g.domain, "DDS domain id (default 0)")->type_name("N")->check(CLI::Range(0u, 232u));
  app->add_flag("--loopback", "loopback-only profile (127.0.0.1, unicast discovery)");
  app->add_option("--peers", g.peers, "unicast discovery peers (two machines)")->type_name("a,b,...");
  app->add_option("--interfaces", g.interfaces, "only these interfaces (addresses or names)")->type_name("a,b,...");
  app->add_option("--mode", o.mode, "ping: fixed rate (paced), or next ping when the pong is back (flood)")
      ->check(CLI::IsMember({"paced", "flood"}))
      ->capture_default_str();
  app->add_option("--rate", o.rate_hz, "paced rate")->type_name("HZ")->check(CLI::PositiveNumber)->capture_default_str();
  app->add_option("--duration", o.duration_s, "measured seconds after warm-up")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--warmup", o.warmup_s, "discarded seconds first")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--id", g.id, "topic namespace (default: the config's vehicle_id, else 0: teleop/v0/ping)")
      ->type_name("N");
  app->add_option("--csv", o.csv, "write every RTT sample [us]")->type_name("FILE");
  app->add_option("--label", o.label, "prefix of the result line")->type_name("TEXT");
  app->add_option("--summary", o.summary,
                  "write the result as YAML (sent, answered, lost, in_flight_at_end, rtt_us percentiles, link counters)")
      ->type_name("FILE");
  app->add_option("--max-rtt", o.max_rtt_s,
                  "ping: longest wait for an answer at the end when no round trip was measured yet")
      ->type_name("S")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--wait", o.wait,
                  "ping: wait on Subscriber::wait (condvar), or spin on take() to measure the listener->waiter hop")
      ->check(CLI::IsMember({"condvar", "spin"}))
      ->capture_default_str();
  app->add_option("--late", o.late,
                  "paced ping woken late: skip missed slots, or send them after the pong in flight (catchup, as "
                  "the raw Fast DDS ping-pong does)")
      ->check(CLI::IsMember({"skip", "catchup"}))
      ->capture_default_str();
  app->footer("exit codes: 0 ok, 1 no pong received / runtime failure, 2 bad arguments");
  return app;
}

// Returns false after printing --help. Throws std::invalid_argument naming the bad option.
bool parse(int argc, char** argv, Options& o) {
  Given g;
  const auto app = make_app(g);
  try {
    app->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app->help().c_str(), stdout);
    return false;
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string(e.what()) + " (see --help)");
  }
  const auto given = [&](const char* option) { return app->count(option) > 0; };
  o = g.o;
  o.dds.name = "linkcheck";
  std::string config_role;
  const std::optional<std::uint32_t> domain = given("--domain") ? std::optional<std::uint32_t>(g.domain) : std::nullopt;
  if (!g.configs.empty()) apply_configs(g.configs, domain, o, config_role);
  if (given("--vendor")) o.dds.vendor = transport::vendor_from_string(g.vendor);
  if (domain) o.dds.domain_id = *domain;
  if (given("--loopback")) o.dds.loopback_only = true;
  if (given("--peers")) split_list(g.peers, o.dds.peers);
  if (given("--interfaces")) split_list(g.interfaces, o.dds.interfaces);
  if (given("--id")) o.vehicle_id = g.id;
  o.role = given("--role") ? g.role : config_role;
  if (o.role.empty()) throw std::invalid_argument("no role: give --role ping|pong, or a station's or a vehicle's --config");
  if (!config_role.empty() && o.role != config_role)  // e.g. --role pong on a station config
    o.impair = service::load_link(config::Map::load_files(g.configs), {"ping", "pong"}).for_stream(o.role);
  return true;
}

transport::Qos ping_qos() {
  transport::Qos q = transport::high_rate_qos();
  q.deadline.reset();  // idle periods between runs are not an error here
  // A link that delays (the impairment layer, a loaded peer) releases bursts: a depth of 1
  // would drop all but the last of a burst in our own reader and count them lost.
  q.depth = 256;
  return q;
}

// The typed result, as YAML (tests read it back; scripts may too).
struct Result {
  std::string role;
  std::uint64_t sent = 0, answered = 0, lost = 0, in_flight_at_end = 0, skipped_slots = 0;
  double waited_s = 0;  // spent waiting for the pongs in flight after the last ping
  stats::Summary rtt_us;
  link::ImpairmentCounters link;  // this side's outgoing stream
};

void write_summary(const std::string& path, const Result& r) {
  std::ofstream f(path);
  const double lost_pct = r.sent ? 100.0 * static_cast<double>(r.lost) / static_cast<double>(r.sent) : 0.0;
  f << "role: " << r.role << "\nsent: " << r.sent << "\nanswered: " << r.answered << "\nlost: " << r.lost
    << "\nlost_percent: " << lost_pct << "\nin_flight_at_end: " << r.in_flight_at_end
    << "\nskipped_slots: " << r.skipped_slots << "\nwaited_s: " << r.waited_s << "\nrtt_us:\n  n: " << r.rtt_us.count
    << "\n  p50: " << r.rtt_us.p50 << "\n  p90: " << r.rtt_us.p90 << "\n  p99: " << r.rtt_us.p99
    << "\n  p99_9: " << r.rtt_us.p999 << "\n  max: " << r.rtt_us.max << "\nlink:\n  offered: " << r.link.offered
    << "\n  delivered: " << r.link.delivered << "\n  dropped_loss: " << r.link.dropped_loss
    << "\n  dropped_outage: " << r.link.dropped_outage << "\n  duplicated: " << r.link.duplicated << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write the summary");
}

template <class T>
std::unique_ptr<link::ImpairedPublisher<T>> publisher(transport::Participant& p, const Options& o, const char* stream) {
  return link::impair(p.create_publisher<T>(transport::topic_name(o.vehicle_id, stream), ping_qos()), o.impair);
}

int run_pong(const Options& o) {
  auto participant = transport::make_participant(o.dds);
  auto pub = publisher<msgs::Ping>(*participant, o, "pong");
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
  std::printf("linkcheck pong: ready (%s, domain %u, teleop/v%u)\n", transport::to_string(o.dds.vendor).c_str(),
              o.dds.domain_id, o.vehicle_id);
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(50ms);
  Result r;
  r.role = "pong";
  {
    std::lock_guard<std::mutex> lock(m);
    sub_ptr = nullptr;
    r.answered = seq;
  }
  r.link = pub->counters();
  std::printf("linkcheck pong: answered %llu pings\n", static_cast<unsigned long long>(seq));
  if (!o.summary.empty()) write_summary(o.summary, r);
  return 0;
}

// The pinger's bookkeeping: which pings were answered (each once, duplicates ignored) and
// the round trips of those sent in the measured window.
class PingBook {
 public:
  PingBook(const Options& o, std::int64_t t_measure) : t_measure_(t_measure) {
    const auto n = static_cast<std::size_t>((o.duration_s + o.warmup_s + 1) * std::max(o.rate_hz, 20000.0));
    answered_.reserve(n);
    rtt_us_.reserve(n);
  }
  std::uint64_t sent() const { return answered_.size(); }
  std::uint64_t answered() const { return answered_count_; }
  std::uint64_t outstanding() const { return sent() - answered_count_; }
  double max_rtt_s() const { return max_rtt_s_; }
  const std::vector<double>& rtt_us() const { return rtt_us_; }
  std::uint64_t on_send() {
    answered_.push_back(false);
    return answered_.size();  // sequence numbers 1, 2, ...
  }
  void on_pong(const msgs::Ping& in, std::int64_t t) {
    if (in.echo_sequence < 1 || in.echo_sequence > answered_.size() || answered_[in.echo_sequence - 1]) return;
    answered_[in.echo_sequence - 1] = true;
    ++answered_count_;
    const double rtt_s = (t - in.echo_stamp_ns) * 1e-9;
    max_rtt_s_ = std::max(max_rtt_s_, rtt_s);
    if (in.echo_stamp_ns >= t_measure_) rtt_us_.push_back(rtt_s * 1e6);
  }

 private:
  std::int64_t t_measure_;
  std::vector<bool> answered_;
  std::uint64_t answered_count_ = 0;
  double max_rtt_s_ = 0;
  std::vector<double> rtt_us_;
};

// Paced pings until t_end; returns the slots skipped after late wake-ups.
std::uint64_t ping_paced(const Options& o, transport::Subscriber<msgs::Ping>& sub, PingBook& book,
                         const std::function<void()>& send, const std::function<void()>& drain, std::int64_t t_end) {
  const bool spin = o.wait == "spin";
  const std::int64_t period = static_cast<std::int64_t>(1e9 / o.rate_hz);
  std::uint64_t skipped = 0;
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
      if (book.outstanding() == 0) {
        sleep_until_ns(next);
        continue;
      }
      if (left > 200'000) sub.wait(std::chrono::nanoseconds(left - 100'000));
      else sleep_until_ns(next);
    }
    // Woken late (descheduled on a loaded machine): skip the missed slots rather than
    // send them in a burst, which would measure queueing behind our own pings and lose
    // them to KEEP_LAST 1 at the pong side, not the link.
    if (o.late == "catchup") {
      const std::int64_t give_up = now_ns() + 100'000'000;
      while (book.outstanding() > 0 && now_ns() < give_up && !g_stop) {
        if (!spin) sub.wait(10ms);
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
  return skipped;
}

// After the last ping: waits for the pongs in flight, up to 1.5 x the largest round trip
// seen + 0.2 s of margin (scheduling, jitter beyond the largest seen), or --max-rtt when
// none came back yet; returns the seconds waited.
double wait_in_flight(const Options& o, transport::Subscriber<msgs::Ping>& sub, PingBook& book,
                      const std::function<void()>& drain) {
  const std::int64_t t0 = now_ns();
  auto deadline = [&] {
    const double bound_s = book.max_rtt_s() > 0 ? 1.5 * book.max_rtt_s() + 0.2 : o.max_rtt_s;
    return t0 + static_cast<std::int64_t>(bound_s * 1e9);
  };
  while (book.outstanding() > 0 && now_ns() < deadline() && !g_stop) {
    sub.wait(10ms);
    drain();
  }
  return (now_ns() - t0) * 1e-9;
}

// Waits (up to 30 s) until the pong side matches in both directions, then lets the reverse
// path settle. False (said on stderr) when it never does.
bool wait_for_pong_side(const Options& o, link::ImpairedPublisher<msgs::Ping>& pub,
                        transport::Subscriber<msgs::Ping>& sub) {
  const auto match_until = std::chrono::steady_clock::now() + 30s;
  while ((pub.matched_count() < 1 || sub.matched_count() < 1) && !g_stop) {
    if (std::chrono::steady_clock::now() > match_until) {
      std::fprintf(stderr, "linkcheck ping: no pong side matched within 30 s on teleop/v%u (domain %u)\n",
                   o.vehicle_id, o.dds.domain_id);
      return false;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);  // let the reverse path settle
  return true;
}

// Closed loop: the next ping once the last one is answered (or given up after 100 ms).
void ping_closed_loop(const Options& o, transport::Subscriber<msgs::Ping>& sub, PingBook& book,
                      const std::function<void()>& send, const std::function<void()>& drain,
                      std::int64_t t_end) {
  const bool spin = o.wait == "spin";
  while (!g_stop && now_ns() < t_end) {
    const std::uint64_t before = book.answered();
    send();
    const std::int64_t give_up = now_ns() + 100'000'000;  // a lost ping must not stall us
    while (book.answered() == before && now_ns() < give_up && !g_stop) {
      if (!spin) sub.wait(50ms);
      drain();
    }
  }
}

// The result line, the RESULT line and the optional CSV of every round trip and summary file.
void report_ping(const Options& o, const Result& r, const PingBook& book) {
  const bool spin = o.wait == "spin";
  const double lost = r.sent ? 100.0 * static_cast<double>(r.lost) / static_cast<double>(r.sent) : 0.0;
  std::printf("%s%s %s%s rtt_us %s lost=%.2f%% sent=%llu skipped_slots=%llu in_flight_at_end=%llu waited=%.2fs\n",
              o.label.empty() ? "" : (o.label + " ").c_str(),
              transport::to_string(o.dds.vendor).c_str(), o.mode.c_str(), spin ? " spin" : "",
              stats::to_string(r.rtt_us).c_str(), lost, static_cast<unsigned long long>(r.sent),
              static_cast<unsigned long long>(r.skipped_slots), static_cast<unsigned long long>(r.in_flight_at_end),
              r.waited_s);
  std::printf("RESULT p50=%.1f p90=%.1f p99=%.1f p999=%.1f n=%zu\n", r.rtt_us.p50, r.rtt_us.p90, r.rtt_us.p99,
              r.rtt_us.p999, r.rtt_us.count);
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    out << "rtt_us\n";
    for (double v : book.rtt_us()) out << v << "\n";
  }
  if (!o.summary.empty()) write_summary(o.summary, r);
}

int run_ping(const Options& o) {
  auto participant = transport::make_participant(o.dds);
  auto pub = publisher<msgs::Ping>(*participant, o, "ping");
  auto sub = participant->create_subscriber<msgs::Ping>(
      transport::topic_name(o.vehicle_id, "pong"), ping_qos());
  if (!wait_for_pong_side(o, *pub, *sub)) return 1;

  const std::int64_t t_measure = now_ns() + static_cast<std::int64_t>(o.warmup_s * 1e9);
  const std::int64_t t_end = t_measure + static_cast<std::int64_t>(o.duration_s * 1e9);
  PingBook book(o, t_measure);
  auto drain = [&] {
    msgs::Ping in;
    while (sub->take(in)) book.on_pong(in, now_ns());
  };
  auto send = [&] {
    msgs::Ping p;
    p.header = {o.vehicle_id, book.on_send(), now_ns()};
    pub->publish(p);
  };

  Result r;
  r.role = "ping";
  if (o.mode == "paced") {
    r.skipped_slots = ping_paced(o, *sub, book, send, drain, t_end);
  } else {
    ping_closed_loop(o, *sub, book, send, drain, t_end);
  }
  r.in_flight_at_end = book.outstanding();
  r.waited_s = wait_in_flight(o, *sub, book, drain);
  r.sent = book.sent();
  r.answered = book.answered();
  r.lost = r.sent - r.answered;
  r.rtt_us = stats::summarize(book.rtt_us());
  r.link = pub->counters();
  report_ping(o, r, book);
  return r.rtt_us.count > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  teleop::runtime::ignore_sigpipe();
  Options o;
  try {
    if (!parse(argc, argv, o)) return 0;  // --help
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-linkcheck: %s\n", e.what());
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
