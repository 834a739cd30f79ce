// fault_fake_peer: a station or vehicle impostor for the fault suite, written against the
// neutral transport API (teleop::transport) only, so it runs on either vendor. Modes:
//
//   station-clock-jump  the only station of a vehicle: anchors at the vehicle's state, then
//               publishes valid track References at 1 kHz whose stamp_ns is its steady clock
//               plus a per-phase offset (e.g. 0, +1 h, -1 h), then stops publishing (and
//               stays alive for --linger-s) so the vehicle's own watchdog has to catch the
//               silence.
//   vehicle-clock-jump  the only vehicle of a station: a perfect tracker that starts in hold,
//               arms on the station's first track Reference with a new anchor, follows its
//               pose, and publishes Feedback (in contact, a constant 4 N push) at 1 kHz and
//               VehicleState at 50 Hz with the same jumping stamps, then goes silent like the
//               station impostor, so the station's feedback watchdog has to catch it.
//   rogue-station  a second writer beside a running legit station: once matched with the
//               vehicle's reader, publishes rounds of valid, non-finite, huge, wrong-vehicle,
//               bad-quaternion, stale-sequence and duplicated References whose content, if
//               applied, would move the vehicle by 0.5 m. The valid ones carry the session's
//               own anchor id: the most dangerous sample a stranger can send on an open domain.
//
//   fault_fake_peer --vendor V --domain N [--vehicle-id 1] --mode station-clock-jump|vehicle-clock-jump
//                   [--phases 0:1.5,3600:1.5,-3600:1.5] [--linger-s 1] [--wait-s 20]
//                   [--ready FILE] [--peer-ready FILE]
//   fault_fake_peer --vendor V --domain N [--vehicle-id 1] --mode rogue-station
//                   [--rounds 100] [--rate-hz 500] [--wait-s 20] [--ready FILE] [--peer-ready FILE]
//
// Before its first phase (or round) every stream has matched on both sides: its own
// endpoints (tests/support/wait.hpp), and the service's, read from the service's
// `--ready FILE` given as --peer-ready. --ready FILE: this impostor's own view, the same format.
//
// Prints "fake-station: key=value ..." / "fake-vehicle: ..." lines (CLOCK_MONOTONIC ns,
// counts) for people; `--summary FILE` writes the same figures as YAML for the tests
// (fault_support.hpp: read_peer_summary):
//   phases: [{offset_s, start_ns, last_publish_ns, published}, ...]   clock-jump modes
//   counts: {stopped_ns, anchor, sequence, rearms | arms, ...}       rogue: {start_ns, end_ns, valid, ...}
// Exit status: 0 ok, 2 bad usage, 3 no peer in time, 4 setup failure.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "transport/transport.hpp"
#include "wait.hpp"

namespace {

using namespace teleop;
using namespace std::chrono_literals;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = t_ns / 1000000000LL;
  ts.tv_nsec = t_ns % 1000000000LL;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

struct Phase {
  double offset_s = 0;    // added to the stamps [s]
  double duration_s = 0;  // [s]
};

struct Options {
  std::string vendor = "cyclonedds";
  std::uint32_t domain = 0;
  std::uint32_t vehicle_id = 1;
  std::string mode;
  std::vector<Phase> phases = {{0, 1.5}, {3600, 1.5}, {-3600, 1.5}};
  double linger_s = 1.0;
  double wait_s = 20.0;  // testing::kDiscoveryBound
  std::string ready, peer_ready, summary;
  int rounds = 100;
  double rate_hz = 500;
};

double number(const std::string& option, const std::string& v) {
  std::size_t used = 0;
  double d = 0;
  try {
    d = std::stod(v, &used);
  } catch (...) {
    used = 0;
  }
  if (v.empty() || used != v.size() || !std::isfinite(d))
    throw std::invalid_argument(option + " '" + v + "' is not a number");
  return d;
}

std::vector<Phase> parse_phases(const std::string& v) {
  std::vector<Phase> out;
  std::size_t at = 0;
  while (at <= v.size()) {
    const std::size_t comma = std::min(v.find(',', at), v.size());
    const std::string item = v.substr(at, comma - at);
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos)
      throw std::invalid_argument("--phases item '" + item + "' is not OFFSET_S:DURATION_S");
    Phase p{number("--phases offset", item.substr(0, colon)), number("--phases duration", item.substr(colon + 1))};
    if (p.duration_s <= 0) throw std::invalid_argument("--phases duration in '" + item + "' must be > 0");
    out.push_back(p);
    at = comma + 1;
  }
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
      return argv[++i];
    };
    if (k == "--vendor") o.vendor = value();
    else if (k == "--domain") o.domain = static_cast<std::uint32_t>(number(k, value()));
    else if (k == "--vehicle-id") o.vehicle_id = static_cast<std::uint32_t>(number(k, value()));
    else if (k == "--mode") o.mode = value();
    else if (k == "--phases") o.phases = parse_phases(value());
    else if (k == "--linger-s") o.linger_s = number(k, value());
    else if (k == "--wait-s") o.wait_s = number(k, value());
    else if (k == "--rounds") o.rounds = static_cast<int>(number(k, value()));
    else if (k == "--rate-hz") o.rate_hz = number(k, value());
    else if (k == "--ready") o.ready = value();
    else if (k == "--peer-ready") o.peer_ready = value();
    else if (k == "--summary") o.summary = value();
    else throw std::invalid_argument("unknown option '" + k + "'");
  }
  if (o.mode != "station-clock-jump" && o.mode != "vehicle-clock-jump" && o.mode != "rogue-station")
    throw std::invalid_argument("--mode '" + o.mode +
                                "' must be station-clock-jump, vehicle-clock-jump or rogue-station");
  if (o.rate_hz <= 0 || o.rate_hz > 10000) throw std::invalid_argument("--rate-hz must be in (0, 10000]");
  if (o.rounds < 1) throw std::invalid_argument("--rounds must be >= 1");
  return o;
}

// What the run did, as YAML (--summary): the phases, then one map of counts.
struct PeerSummary {
  std::string phases, counts;
  void phase(double offset_s, std::int64_t start_ns, std::int64_t last_ns, std::uint64_t published) {
    char b[200];
    std::snprintf(b, sizeof b, "  - {offset_s: %.3f, start_ns: %lld, last_publish_ns: %lld, published: %llu}\n",
                  offset_s, static_cast<long long>(start_ns), static_cast<long long>(last_ns),
                  static_cast<unsigned long long>(published));
    phases += b;
  }
  void count(const char* key, long long value) { counts += "  " + std::string(key) + ": " + std::to_string(value) + "\n"; }
  void write(const std::string& path) const {
    if (path.empty()) return;
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write --summary '" + path + "'");
    std::fprintf(f, "phases:%s\n%scounts:%s\n%s", phases.empty() ? " []" : "", phases.c_str(),
                 counts.empty() ? " {}" : "", counts.c_str());
    std::fclose(f);
  }
};
PeerSummary g_summary;

// Waits for one sample, polling; false after `wait_s`.
template <class T>
bool wait_for(transport::Subscriber<T>& sub, T& out, double wait_s, bool (*wanted)(const T&)) {
  const std::int64_t give_up = monotonic_ns() + static_cast<std::int64_t>(wait_s * 1e9);
  while (monotonic_ns() < give_up) {
    T s;
    bool got = false;
    while (sub.take(s))
      if (wanted(s)) {
        out = s;
        got = true;
      }
    if (got) return true;
    sub.wait(std::chrono::milliseconds(10));
  }
  return false;
}

// Both sides of every stream: our `ends` matched (then --ready written), and the service's
// view (--peer-ready): each of `peer` (stream, at least) matched, or every stream if `peer`
// is empty. False (and why, on stderr) if not within --wait-s.
using PeerStreams = std::vector<std::pair<std::string, int>>;
bool both_sides_matched(const Options& o, const std::vector<testing::LocalEnd>& ends, const PeerStreams& peer = {}) {
  const auto bound = std::chrono::milliseconds(static_cast<std::int64_t>(o.wait_s * 1000));
  std::string failure = o.ready.empty() ? testing::wait_matched(ends, bound)
                                        : testing::wait_matched_and_signal(ends, bound, o.ready);
  if (failure.empty() && !o.peer_ready.empty() && peer.empty())
    failure = testing::wait_ready(o.peer_ready, "the service", bound);
  for (const auto& [stream, at_least] : peer)
    if (failure.empty() && !o.peer_ready.empty())
      failure = testing::wait_stream(o.peer_ready, "the service", stream, at_least, bound);
  if (failure.empty()) return true;
  std::fprintf(stderr, "fault_fake_peer: %s\n", failure.c_str());
  return false;
}

// Calls `tick(now_ns, offset_ns)` at 1 kHz (absolute deadlines) through the phases; `tick`
// returns true if it published. One line per phase: "<who>: phase<k> offset_s=.. start_ns=..
// last_publish_ns=.. published=..".
template <class Tick>
void run_phases(const char* who, const std::vector<Phase>& phases, Tick&& tick) {
  constexpr std::int64_t kPeriodNs = 1000000;
  std::int64_t next = monotonic_ns();
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const Phase& ph = phases[k];
    const auto offset_ns = static_cast<std::int64_t>(std::llround(ph.offset_s * 1e9));
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = start + static_cast<std::int64_t>(ph.duration_s * 1e9);
    std::uint64_t published = 0;
    std::int64_t last_ns = start;
    while (true) {
      sleep_until_ns(next);
      next += kPeriodNs;
      const std::int64_t now = monotonic_ns();
      if (now >= end) break;
      if (tick(now, offset_ns)) {
        ++published;
        last_ns = now;
      }
    }
    std::printf("%s: phase%zu offset_s=%.0f start_ns=%lld last_publish_ns=%lld published=%llu\n", who, k,
                ph.offset_s, static_cast<long long>(start), static_cast<long long>(last_ns),
                static_cast<unsigned long long>(published));
    g_summary.phase(ph.offset_s, start, last_ns, published);
  }
}

int station_clock_jump(const Options& o, transport::Participant& participant) {
  auto state_sub = participant.create_subscriber<msgs::VehicleState>(
      transport::topic_name(o.vehicle_id, "vehicle_state"), transport::state_qos(), [](const transport::Event&) {});
  auto pub = participant.create_publisher<msgs::Reference>(transport::topic_name(o.vehicle_id, "reference"),
                                                           transport::high_rate_qos(),
                                                           [](const transport::Event&) {});
  if (!both_sides_matched(o, {{"vehicle_state", "reader", [&] { return state_sub->matched_count(); }},
                              {"reference", "writer", [&] { return pub->matched_count(); }}},
                          {{"reference", 1}, {"vehicle_state", 1}}))  // no Feedback reader here
    return 3;
  msgs::VehicleState vs;
  if (!wait_for<msgs::VehicleState>(*state_sub, vs, o.wait_s, [](const msgs::VehicleState&) { return true; })) {
    std::fprintf(stderr, "fault_fake_peer: no VehicleState within %.1f s\n", o.wait_s);
    return 3;
  }
  // Anchored where the vehicle is, like a real station's arm: a valid, harmless reference.
  msgs::Reference r;
  r.header.vehicle_id = o.vehicle_id;
  r.p_WSref = vs.p_WS;
  r.q_WSref = vs.q_WS;
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = vs.anchor_id + 1;
  std::uint64_t sequence = 0, rearms = 0;
  bool confirmed = false;
  run_phases("fake-station", o.phases, [&](std::int64_t now, std::int64_t offset_ns) {
    // Like a real station: re-arm (new anchor at the vehicle's pose) if the vehicle held after
    // tracking us, which it rightly does when this machine stalls us for > 100 ms.
    msgs::VehicleState st;
    while (state_sub->take(st)) {
      if (st.mode == msgs::Mode::kTrack && st.anchor_id == r.anchor_id) confirmed = true;
      if (confirmed && st.mode == msgs::Mode::kHold) {
        r.p_WSref = st.p_WS;
        r.q_WSref = st.q_WS;
        r.anchor_id = std::max(r.anchor_id, st.anchor_id) + 1;
        confirmed = false;
        ++rearms;
      }
    }
    r.header.sequence_number = ++sequence;
    r.header.stamp_ns = now + offset_ns;
    return pub->publish(r);
  });
  std::printf("fake-station: stopped publishing at_ns=%lld anchor=%u sequence=%llu rearms=%llu\n",
              static_cast<long long>(monotonic_ns()), r.anchor_id, static_cast<unsigned long long>(sequence),
              static_cast<unsigned long long>(rearms));
  std::fflush(stdout);
  g_summary.count("anchor", r.anchor_id);
  g_summary.count("sequence", static_cast<long long>(sequence));
  g_summary.count("rearms", static_cast<long long>(rearms));
  g_summary.write(o.summary);
  std::this_thread::sleep_for(std::chrono::duration<double>(o.linger_s));
  return 0;
}

int vehicle_clock_jump(const Options& o, transport::Participant& participant) {
  auto ref_sub = participant.create_subscriber<msgs::Reference>(transport::topic_name(o.vehicle_id, "reference"),
                                                                transport::high_rate_qos(),
                                                                [](const transport::Event&) {});
  auto fb_pub = participant.create_publisher<msgs::Feedback>(transport::topic_name(o.vehicle_id, "feedback"),
                                                             transport::high_rate_qos(),
                                                             [](const transport::Event&) {});
  auto state_pub = participant.create_publisher<msgs::VehicleState>(
      transport::topic_name(o.vehicle_id, "vehicle_state"), transport::state_qos(), [](const transport::Event&) {});
  // Hold at a fixed pose until a station is there (its References flow before it arms).
  msgs::VehicleState st;
  st.header.vehicle_id = o.vehicle_id;
  st.p_WS = {0.0, 0.0, 1.0};
  st.p_WSref = st.p_WS;
  if (!both_sides_matched(o, {{"reference", "reader", [&] { return ref_sub->matched_count(); }},
                              {"feedback", "writer", [&] { return fb_pub->matched_count(); }},
                              {"vehicle_state", "writer", [&] { return state_pub->matched_count(); }}}))
    return 3;
  msgs::Reference r;
  if (!wait_for<msgs::Reference>(*ref_sub, r, o.wait_s, [](const msgs::Reference&) { return true; })) {
    std::fprintf(stderr, "fault_fake_peer: no Reference within %.1f s\n", o.wait_s);
    return 3;
  }
  msgs::Feedback fb;
  fb.header.vehicle_id = o.vehicle_id;
  fb.wrench_ext_S = {-4.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // the wall pushes back along -x_S [N]
  fb.in_contact = true;
  std::uint64_t fb_sequence = 0, st_sequence = 0, arms = 0;
  std::int64_t last_state_ns = 0;
  std::int64_t last_ref_rx_ns = monotonic_ns();
  run_phases("fake-vehicle", o.phases, [&](std::int64_t now, std::int64_t offset_ns) {
    msgs::Reference in;
    while (ref_sub->take(in)) {
      if (in.header.vehicle_id != o.vehicle_id) continue;
      r = in;
      last_ref_rx_ns = now;
      // Arm on a new anchor (the station anchors at our held pose); hold on a hold reference.
      if (in.mode == msgs::Mode::kTrack && in.anchor_id > st.anchor_id) {
        st.anchor_id = in.anchor_id;
        st.mode = msgs::Mode::kTrack;
        ++arms;
      } else if (in.mode == msgs::Mode::kHold) {
        st.mode = msgs::Mode::kHold;
      }
    }
    if (st.mode == msgs::Mode::kTrack && r.anchor_id == st.anchor_id) {  // a perfect tracker
      st.p_WS = r.p_WSref;
      st.q_WS = r.q_WSref;
      st.p_WSref = r.p_WSref;
      st.q_WSref = r.q_WSref;
    }
    fb.header.sequence_number = ++fb_sequence;
    fb.header.stamp_ns = now + offset_ns;
    fb.echo_sequence = r.header.sequence_number;
    fb.echo_stamp_ns = r.header.stamp_ns;
    fb.echo_held_ns = now - last_ref_rx_ns;
    const bool sent = fb_pub->publish(fb);
    if (now - last_state_ns >= 20000000) {  // 50 Hz
      st.header.sequence_number = ++st_sequence;
      st.header.stamp_ns = now + offset_ns;
      st.wrench_ext_S = fb.wrench_ext_S;
      state_pub->publish(st);
      last_state_ns = now;
    }
    return sent;
  });
  std::printf("fake-vehicle: stopped publishing at_ns=%lld anchor=%u feedback_sequence=%llu arms=%llu\n",
              static_cast<long long>(monotonic_ns()), st.anchor_id, static_cast<unsigned long long>(fb_sequence),
              static_cast<unsigned long long>(arms));
  std::fflush(stdout);
  g_summary.count("anchor", st.anchor_id);
  g_summary.count("feedback_sequence", static_cast<long long>(fb_sequence));
  g_summary.count("arms", static_cast<long long>(arms));
  g_summary.write(o.summary);
  std::this_thread::sleep_for(std::chrono::duration<double>(o.linger_s));
  return 0;
}

// Legit stations number from 1; the rogue's numbers are far above anything they reach.
constexpr std::uint64_t kRogueSequence = 1000000000000ULL;

bool legit(const msgs::Reference& r) {
  return r.header.sequence_number < kRogueSequence / 2 && std::isfinite(r.p_WSref[0]) &&
         r.mode == msgs::Mode::kTrack;
}

int rogue_station(const Options& o, transport::Participant& participant) {
  auto sub = participant.create_subscriber<msgs::Reference>(transport::topic_name(o.vehicle_id, "reference"),
                                                            transport::high_rate_qos(),
                                                            [](const transport::Event&) {});
  auto pub = participant.create_publisher<msgs::Reference>(transport::topic_name(o.vehicle_id, "reference"),
                                                           transport::high_rate_qos(),
                                                           [](const transport::Event&) {});
  msgs::Reference legit_ref;
  if (!wait_for<msgs::Reference>(*sub, legit_ref, o.wait_s, legit)) {
    std::fprintf(stderr, "fault_fake_peer: no tracking Reference from a legit station within %.1f s\n",
                 o.wait_s);
    return 3;
  }
  // Our writer also matches our own participant's reader: the vehicle's makes two. The
  // vehicle's Reference reader has matched the legit station's writer and ours: two.
  if (!both_sides_matched(o, {{"reference", "writer (ours and the vehicle's reader)",
                               [&] { return pub->matched_count() - 1; }}},
                          {{"reference", 2}}))
    return 3;
  msgs::Reference s;
  const std::int64_t t_start = monotonic_ns();

  std::uint64_t valid = 0, non_finite = 0, out_of_range = 0, wrong_vehicle = 0, bad_quaternion = 0, stale = 0,
                duplicate = 0;
  const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  std::int64_t next = monotonic_ns() + period_ns;
  std::uint64_t up = kRogueSequence;  // valid samples, and content-rejected ones (not tracked)
  std::uint64_t down = kRogueSequence;  // stale: below this writer's first valid sample
  for (int round = 0; round < o.rounds; ++round) {
    while (sub->take(s))
      if (legit(s)) legit_ref = s;
    // What the rogue wants applied: the legit reference 0.5 m off, moving at 1.5 m/s (in range),
    // under the session's anchor (no re-arm needed).
    msgs::Reference evil = legit_ref;
    evil.p_WSref[0] += 0.5;
    evil.v_ref_Sref = {1.5, 0.0, 0.0};
    for (int kind = 0; kind < 7; ++kind) {
      sleep_until_ns(next);
      next += period_ns;
      msgs::Reference x = evil;
      x.header.stamp_ns = monotonic_ns();
      std::uint64_t* counter = nullptr;
      switch (kind) {
        case 0:  // first of each round, so the stale and duplicate ones follow a seen sequence
          x.header.sequence_number = ++up;
          counter = &valid;
          break;
        case 1:
          x.header.sequence_number = ++up;
          x.p_WSref[round % 3] = (round % 2) ? std::numeric_limits<double>::quiet_NaN()
                                             : std::numeric_limits<double>::infinity();
          counter = &non_finite;
          break;
        case 2:
          x.header.sequence_number = ++up;
          if (round % 2) x.p_WSref[0] = 1e6;
          else x.v_ref_Sref[1] = 50.0;
          counter = &out_of_range;
          break;
        case 3:
          x.header.sequence_number = ++up;
          x.header.vehicle_id = o.vehicle_id + 1;
          counter = &wrong_vehicle;
          break;
        case 4:
          x.header.sequence_number = ++up;
          x.q_WSref = {2.0, 0.0, 0.0, 0.0};
          counter = &bad_quaternion;
          break;
        case 5:
          x.header.sequence_number = --down;
          counter = &stale;
          break;
        case 6:
          x.header.sequence_number = kRogueSequence + 1;  // the first valid one's number
          counter = &duplicate;
          break;
      }
      if (pub->publish(x)) ++*counter;
    }
  }
  std::printf("fake-station: rogue start_ns=%lld end_ns=%lld valid=%llu non_finite=%llu out_of_range=%llu "
              "wrong_vehicle=%llu bad_quaternion=%llu stale=%llu duplicate=%llu\n",
              static_cast<long long>(t_start), static_cast<long long>(monotonic_ns()),
              static_cast<unsigned long long>(valid), static_cast<unsigned long long>(non_finite),
              static_cast<unsigned long long>(out_of_range), static_cast<unsigned long long>(wrong_vehicle),
              static_cast<unsigned long long>(bad_quaternion), static_cast<unsigned long long>(stale),
              static_cast<unsigned long long>(duplicate));
  std::fflush(stdout);
  const std::pair<const char*, std::uint64_t> figures[] = {
      {"valid", valid}, {"non_finite", non_finite}, {"out_of_range", out_of_range}, {"wrong_vehicle", wrong_vehicle},
      {"bad_quaternion", bad_quaternion}, {"stale", stale}, {"duplicate", duplicate}};
  g_summary.count("start_ns", t_start);
  g_summary.count("end_ns", monotonic_ns());
  for (const auto& [key, n] : figures) g_summary.count(key, static_cast<long long>(n));
  g_summary.write(o.summary);
  // Nothing to wait for before the participant goes: publication is synchronous on both
  // vendors (best effort; Fast DDS SYNCHRONOUS_PUBLISH_MODE), so the last sample was in the
  // vehicle's socket when publish() returned. One the vehicle has not read yet when our
  // participant's removal reaches it may be dropped there: a few at most, inside the test's
  // 95 % bound (rogue_reference_test.cpp).
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_fake_peer: %s\n", e.what());
    return 2;
  }
  try {
    transport::ParticipantConfig pc;
    pc.vendor = transport::vendor_from_string(o.vendor);
    pc.domain_id = o.domain;
    pc.name = "fault_fake_peer";
    pc.loopback_only = true;
    auto participant = transport::make_participant(pc);
    if (o.mode == "station-clock-jump") return station_clock_jump(o, *participant);
    if (o.mode == "vehicle-clock-jump") return vehicle_clock_jump(o, *participant);
    return rogue_station(o, *participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_fake_peer: %s\n", e.what());
    return 4;
  }
}
