#include "pairs.hpp"

#include <dirent.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "harness.hpp"
#include "runtime/realtime_loop.hpp"
#include "transport/transport.hpp"

namespace teleop::scale {
namespace {

using integration::Service;
using integration::ServiceRun;
using testing::ChildProcess;

// --- CPU per thread --------------------------------------------------------------------------

struct ThreadTime {
  std::string name;
  std::int64_t ns = 0;
};
using Snapshot = std::map<long, ThreadTime>;  // tid -> name, on-CPU ns

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

Snapshot snapshot(pid_t pid) {
  Snapshot s;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  std::unique_ptr<DIR, int (*)(DIR*)> d(opendir(dir.c_str()), closedir);
  if (!d) return s;
  while (const dirent* e = readdir(d.get())) {
    if (e->d_name[0] == '.') continue;
    const std::string task = dir + "/" + e->d_name;
    const std::string stat = first_line(task + "/schedstat");  // "on-cpu-ns wait-ns slices"
    if (stat.empty()) continue;
    s[std::atol(e->d_name)] = {first_line(task + "/comm"), std::atoll(stat.c_str())};
  }
  return s;
}

// Threads alive at both ends count their difference; a thread born in the window counts
// all of its time (one that ended inside it is missed: none do in a steady run).
ProcessCost cost_between(const Snapshot& a, const Snapshot& b, double wall_s) {
  ProcessCost c;
  for (const auto& [tid, t] : b) {
    const auto before = a.find(tid);
    const double s = static_cast<double>(t.ns - (before == a.end() ? 0 : before->second.ns)) * 1e-9;
    const double pct = 100.0 * s / wall_s;
    c.by_thread[t.name] += pct;
    c.percent += pct;
  }
  return c;
}

// --- network namespaces ----------------------------------------------------------------------

void sh(const std::string& cmd) {
  if (std::system((cmd + " 2>/dev/null").c_str()) != 0) throw std::runtime_error("'" + cmd + "' failed");
}

// Two namespaces joined by a veth: the vehicles' (10.77.0.1) and the stations' (10.77.0.2),
// the addresses of deploy/config/*_two_machines.yaml. Removed on destruction.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string tag = std::to_string(getpid());
    vehicle_ = "teleop-scale-veh-" + tag;
    station_ = "teleop-scale-sta-" + tag;
    sh("ip netns add " + vehicle_);
    sh("ip netns add " + station_);
    sh("ip link add vh0 netns " + vehicle_ + " type veth peer name st0 netns " + station_);
    up(vehicle_, "vh0", "10.77.0.1");
    up(station_, "st0", "10.77.0.2");
  }
  ~TwoHosts() {
    std::system(("ip netns del " + vehicle_ + " 2>/dev/null").c_str());
    std::system(("ip netns del " + station_ + " 2>/dev/null").c_str());
  }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;
  const std::string& of(Service s) const { return s == Service::kStation ? station_ : vehicle_; }

 private:
  static void up(const std::string& ns, const std::string& dev, const std::string& addr) {
    sh("ip -n " + ns + " link set lo up");
    sh("ip -n " + ns + " addr add " + addr + "/24 dev " + dev);
    sh("ip -n " + ns + " link set " + dev + " up");
    sh("ip -n " + ns + " route add 224.0.0.0/4 dev " + dev);
  }
  std::string vehicle_, station_;
};

std::unique_ptr<ChildProcess> launch(Service s, const ServiceRun& run, const TwoHosts* hosts) {
  if (!hosts) return integration::start(s, run);
  std::vector<std::string> args = {"netns", "exec", hosts->of(s), integration::service_binary(s)};
  for (auto& a : integration::service_args(s, run)) args.push_back(a);
  return std::make_unique<ChildProcess>("/usr/sbin/ip", args, run.output);  // ip execs: same pid
}

// --- CPU hog ---------------------------------------------------------------------------------

// One SCHED_FIFO 90 spinner per CPU (the services run SCHED_OTHER, or FIFO below 90), from
// `start_ns` for `seconds`. The kernel's RT throttling (sched_rt_runtime_us, 95 % by default)
// leaves the rest of each second to everything else. Returns the spinners' pids.
std::vector<pid_t> start_hog(std::int64_t start_ns, double seconds) {
  std::vector<pid_t> pids;
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  for (long cpu = 0; cpu < cpus; ++cpu) {
    const pid_t pid = fork();
    if (pid == 0) {
      while (integration::monotonic_ns() < start_ns) usleep(1000);
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<int>(cpu), &set);
      sched_setaffinity(0, sizeof set, &set);
      sched_param sp{};
      sp.sched_priority = 90;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) _exit(3);
      const auto end = start_ns + static_cast<std::int64_t>(seconds * 1e9);
      volatile std::uint64_t spin = 0;
      while (integration::monotonic_ns() < end) ++spin;
      _exit(0);
    }
    pids.push_back(pid);
  }
  return pids;
}

double reap_hog(const std::vector<pid_t>& pids) {
  double cpu_s = 0;
  for (const pid_t pid : pids) {
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) != pid) continue;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error("the CPU hog could not run at SCHED_FIFO 90 (needs root / CAP_SYS_NICE)");
    cpu_s += static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
             static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  }
  return cpu_s;
}

void sleep_until(std::int64_t t_ns) {
  const std::int64_t now = integration::monotonic_ns();
  if (t_ns > now) std::this_thread::sleep_for(std::chrono::nanoseconds(t_ns - now));
}

struct Pair {
  ServiceRun station, vehicle;
  std::unique_ptr<ChildProcess> station_proc, vehicle_proc;
};

ServiceRun run_of(const PairsOptions& o, Service s, std::uint32_t id, const std::string& scenario) {
  const std::string name = std::string(s == Service::kStation ? "station" : "vehicle") + "_v" + std::to_string(id);
  ServiceRun r = integration::service_run(s == Service::kStation ? o.station_vendor : o.vehicle_vendor, o.domain,
                                          scenario, 0, o.dir, name, o.record);
  r.vehicle_id = id;
  r.overlays = s == Service::kStation ? o.station_overlays : o.vehicle_overlays;
  if (o.netns)
    r.overlays.insert(r.overlays.begin(),
                      testing::source_path(s == Service::kStation ? "deploy/config/station_two_machines.yaml"
                                                                  : "deploy/config/vehicle_two_machines.yaml"));
  if (s == Service::kVehicle) r.duration_s = 120;  // safety cap; stopped after its station
  return r;
}

double armed_after(const std::string& station_log, std::int64_t t0) {
  integration::Recording rec(station_log);
  const auto& mode = rec.channel<log::signals::ModeSignal>("station/mode");
  rec.read();
  const std::int64_t t = integration::first_track_ns(mode);
  return t < 0 ? -1 : static_cast<double>(t - t0) * 1e-9;
}

}  // namespace

bool PairResult::contact() const {
  return station.max_contact_force_N >= 3.0 && vehicle.max_contact_force_N >= 3.0;
}
std::uint64_t PairResult::rejects() const {
  return vehicle.reference.rejected_invalid() + station.feedback.rejected_invalid() + station.state.rejected_invalid();
}
std::uint64_t PairResult::late() const {
  const auto v = safety::Verdict::kLate;
  return vehicle.reference.rejected(v) + station.feedback.rejected(v) + station.state.rejected(v);
}
std::uint64_t PairResult::cross_talk() const {
  const auto v = safety::Verdict::kWrongVehicle;
  return vehicle.reference.rejected(v) + station.feedback.rejected(v) + station.state.rejected(v);
}
std::uint64_t PairResult::writer_sessions() const {
  return vehicle.reference.writer_sessions + station.feedback.writer_sessions + station.state.writer_sessions;
}

PairsRun run_pairs(const PairsOptions& o) {
  if (o.dir.empty()) throw std::invalid_argument("run_pairs: no dir");
  const std::string scenario = o.scenario.empty() ? integration::scenario_path("push_short.yaml") : o.scenario;
  std::unique_ptr<TwoHosts> hosts;
  if (o.netns) hosts = std::make_unique<TwoHosts>();

  std::vector<Pair> pairs(static_cast<std::size_t>(o.pairs));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto id = static_cast<std::uint32_t>(i + 1);
    pairs[i].station = run_of(o, Service::kStation, id, scenario);
    pairs[i].vehicle = run_of(o, Service::kVehicle, id, scenario);
  }
  const std::int64_t t0 = integration::monotonic_ns();
  for (auto& p : pairs) p.vehicle_proc = launch(Service::kVehicle, p.vehicle, hosts.get());
  for (auto& p : pairs) p.station_proc = launch(Service::kStation, p.station, hosts.get());
  const std::int64_t t_last = integration::monotonic_ns();

  PairsRun run;
  std::vector<pid_t> hog;
  if (o.hog_at_s > 0) {
    run.hog_from_ns = t_last + static_cast<std::int64_t>(o.hog_at_s * 1e9);
    run.hog_to_ns = run.hog_from_ns + static_cast<std::int64_t>(o.hog_s * 1e9);
    hog = start_hog(run.hog_from_ns, o.hog_s);
  }

  const std::int64_t w0 = t_last + static_cast<std::int64_t>(o.window_from_s * 1e9);
  const std::int64_t w1 = w0 + static_cast<std::int64_t>(o.window_s * 1e9);
  std::vector<Snapshot> before(2 * pairs.size()), after(2 * pairs.size());
  Snapshot floor_before;
  runtime::RealtimeLoop floor_loop({});
  if (o.floor) floor_loop.start([](const runtime::Tick&) {});
  sleep_until(w0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    before[2 * i] = snapshot(pairs[i].station_proc->pid());
    before[2 * i + 1] = snapshot(pairs[i].vehicle_proc->pid());
  }
  if (o.floor) floor_before = snapshot(getpid());
  sleep_until(w1);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    after[2 * i] = snapshot(pairs[i].station_proc->pid());
    after[2 * i + 1] = snapshot(pairs[i].vehicle_proc->pid());
  }
  if (o.floor) {
    run.floor_pct = cost_between(floor_before, snapshot(getpid()), static_cast<double>(w1 - w0) * 1e-9).by_thread["rt-loop"];
    floor_loop.stop();
  }

  for (auto& p : pairs) p.station_proc->wait(std::chrono::seconds(90));
  for (auto& p : pairs) p.vehicle_proc->signal(SIGTERM);
  if (!hog.empty()) run.hog_cpu_s = reap_hog(hog);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    Pair& p = pairs[i];
    PairResult r;
    r.id = p.station.vehicle_id;
    r.station_rc = p.station_proc->wait(std::chrono::seconds(1));
    if (r.station_rc < 0) r.station_rc = p.station_proc->stop();
    r.vehicle_rc = p.vehicle_proc->stop(std::chrono::seconds(10));
    r.station_out = p.station.output;
    r.vehicle_out = p.vehicle.output;
    r.station_log = p.station.log;
    r.vehicle_log = p.vehicle.log;
    if (r.station_rc == 0) r.station = service::read_station_summary(p.station.summary);
    if (r.vehicle_rc == 0) r.vehicle = service::read_vehicle_summary(p.vehicle.summary);
    const double wall = static_cast<double>(w1 - w0) * 1e-9;
    r.station_cost = cost_between(before[2 * i], after[2 * i], wall);
    r.vehicle_cost = cost_between(before[2 * i + 1], after[2 * i + 1], wall);
    if (o.record && r.station_rc == 0) r.armed_after_s = armed_after(p.station.log, t0);
    run.pairs.push_back(r);
  }
  run.all_armed_after_s = 0;
  for (const auto& r : run.pairs)
    run.all_armed_after_s = r.armed_after_s < 0 || run.all_armed_after_s < 0 ? -1
                                                                             : std::max(run.all_armed_after_s, r.armed_after_s);
  return run;
}

namespace {
double overrun_pct(const service::LoopSummary& l) {
  return l.cycles ? 100.0 * static_cast<double>(l.overruns) / static_cast<double>(l.cycles) : 0.0;
}
}  // namespace

std::string pair_table(const PairsRun& run) {
  std::ostringstream out;
  char line[320];
  out << "pair | exit st/ve | contact | rejects | late | x-talk | sessions | RTT p50/p99 us | overruns st/ve % | "
         "CPU st/ve % | armed s\n";
  double rtt50 = 0, rtt99 = 0, over = 0, cpu = 0;
  for (const auto& r : run.pairs) {
    std::snprintf(line, sizeof line, "%4u | %d/%d | %s | %llu | %llu | %llu | %llu | %.0f/%.0f | %.2f/%.2f | %.1f/%.1f | %.2f\n",
                  r.id, r.station_rc, r.vehicle_rc, r.contact() ? "yes" : "NO",
                  static_cast<unsigned long long>(r.rejects()), static_cast<unsigned long long>(r.late()),
                  static_cast<unsigned long long>(r.cross_talk()),
                  static_cast<unsigned long long>(r.writer_sessions()), r.station.rtt_us.p50, r.station.rtt_us.p99,
                  overrun_pct(r.station.loop), overrun_pct(r.vehicle.loop), r.station_cost.percent,
                  r.vehicle_cost.percent, r.armed_after_s);
    out << line;
    rtt50 = std::max(rtt50, r.station.rtt_us.p50);
    rtt99 = std::max(rtt99, r.station.rtt_us.p99);
    over = std::max({over, overrun_pct(r.station.loop), overrun_pct(r.vehicle.loop)});
    cpu = std::max({cpu, r.station_cost.percent, r.vehicle_cost.percent});
  }
  std::snprintf(line, sizeof line,
                "worst: RTT p50 %.0f us, p99 %.0f us, overruns %.2f %%, CPU %.1f %% of a core; all armed after %.2f s\n",
                rtt50, rtt99, over, cpu, run.all_armed_after_s);
  out << line;
  if (run.floor_pct >= 0) {
    std::snprintf(line, sizeof line, "floor: an empty 1 kHz loop cost %.2f %% of a core in the same window\n", run.floor_pct);
    out << line;
  }
  return out.str();
}

std::string thread_table(const PairsRun& run) {
  std::map<std::string, double> station, vehicle;
  for (const auto& r : run.pairs) {
    for (const auto& [name, pct] : r.station_cost.by_thread) station[name] += pct;
    for (const auto& [name, pct] : r.vehicle_cost.by_thread) vehicle[name] += pct;
  }
  const double n = static_cast<double>(std::max<std::size_t>(run.pairs.size(), 1));
  std::map<std::string, std::pair<double, double>> rows;
  for (const auto& [name, pct] : station) rows[name].first = pct / n;
  for (const auto& [name, pct] : vehicle) rows[name].second = pct / n;
  std::ostringstream out;
  char line[160];
  out << "thread | station % | vehicle % (of one core, mean over pairs)\n";
  double ts = 0, tv = 0;
  for (const auto& [name, p] : rows) {
    std::snprintf(line, sizeof line, "%-15s | %6.2f | %6.2f\n", name.c_str(), p.first, p.second);
    out << line;
    ts += p.first;
    tv += p.second;
  }
  std::snprintf(line, sizeof line, "%-15s | %6.2f | %6.2f\n", "total", ts, tv);
  out << line;
  return out.str();
}

namespace {

// Per accepted reference: its delay (receive - stamp) minus the smallest delay of the
// references accepted in the 7 s before it. safety::LateFilter's window holds at least those
// (and the late ones, slower still), so a receiver that applies no late sample keeps this at
// or below its limit. Returns the largest [ms].
double max_excess_delay_ms(const std::vector<integration::Stamped<msgs::Reference>>& received) {
  constexpr std::int64_t kWindowNs = 7'000'000'000;
  std::deque<std::pair<std::int64_t, std::int64_t>> fastest;  // (receive, delay), delays rising
  std::int64_t worst = 0;
  for (const auto& r : received) {
    const std::int64_t delay = r.log_ns - r.value.header.stamp_ns;
    while (!fastest.empty() && fastest.back().second >= delay) fastest.pop_back();
    fastest.emplace_back(r.log_ns, delay);
    while (fastest.front().first <= r.log_ns - kWindowNs) fastest.pop_front();
    worst = std::max(worst, delay - fastest.front().second);
  }
  return static_cast<double>(worst) * 1e-6;
}

}  // namespace

OverloadReport overload_report(const PairResult& pair, const PairsRun& run) {
  integration::Recording vlog(pair.vehicle_log);
  const auto& mode = vlog.channel<log::signals::ModeSignal>("vehicle/mode");
  const auto& received = vlog.channel<msgs::Reference>(transport::topic_name(pair.id, "reference") + "/received");
  vlog.read();
  OverloadReport o;
  o.track = integration::track_report(mode, received, run.hog_from_ns - 1'000'000'000, run.hog_to_ns + 3'000'000'000);
  o.max_excess_delay_ms = max_excess_delay_ms(received);
  for (std::size_t i = 1; i < received.size(); ++i) {
    const msgs::Reference &a = received[i - 1].value, &b = received[i].value;
    o.in_order = o.in_order && b.header.sequence_number > a.header.sequence_number;
    o.max_age_ms = std::max(o.max_age_ms, static_cast<double>(received[i].log_ns - b.header.stamp_ns) * 1e-6);
    if (a.mode != msgs::Mode::kTrack || b.mode != msgs::Mode::kTrack || a.anchor_id != b.anchor_id) continue;
    const double dt = static_cast<double>(b.header.stamp_ns - a.header.stamp_ns) * 1e-9;
    for (int k = 0; k < 3; ++k) o.max_reference_speed_mps = std::max(o.max_reference_speed_mps, std::abs(b.p_WSref[k] - a.p_WSref[k]) / dt);
  }
  for (const auto& m : mode)
    if (m.log_ns >= run.hog_to_ns && m.value.mode == 1) {
      o.tracking_after_ms = static_cast<double>(m.log_ns - run.hog_to_ns) * 1e-6;
      break;
    }
  return o;
}

std::string overload_table(const PairsRun& run) {
  std::ostringstream out;
  out << "pair | holds watchdog/commanded/unexplained | max ref gap ms | in order | max age ms | over fastest ms | "
         "late refused | max ref speed m/s | tracking after hog ms\n";
  char line[240];
  for (const auto& r : run.pairs) {
    const OverloadReport o = overload_report(r, run);
    std::snprintf(line, sizeof line, "%4u | %d/%d/%d | %.1f | %s | %.1f | %.1f | %llu | %.3f | %.0f\n", r.id,
                  o.track.watchdog_holds, o.track.commanded_holds, o.track.unexplained_holds,
                  o.track.max_reference_gap_ms, o.in_order ? "yes" : "NO", o.max_age_ms, o.max_excess_delay_ms,
                  static_cast<unsigned long long>(r.late()), o.max_reference_speed_mps, o.tracking_after_ms);
    out << line;
  }
  return out.str();
}

}  // namespace teleop::scale
