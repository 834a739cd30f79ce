// How precisely ImpairedPublisher releases samples: a 1 kHz producer publishes through the
// decorator over the inproc transport; for every sample we record how late the release
// thread called the wrapped publish() relative to the intended release time, and how late the
// sample reached the subscriber's data handler. Also times the pure model per sample.
//
//   link_release_lateness_bench [--seconds 10] [--delay-ms 20] [--jitter-ms 0] [--rate-hz 1000]
//                               [--fifo 0]   (SCHED_FIFO priority of producer and release thread)
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "link/impaired_publisher.hpp"
#include "stats/percentiles.hpp"

using namespace teleop;
using link::TimeNs;

namespace {

void print_percentiles(const char* what, std::vector<double> us) {
  if (us.empty()) {
    std::printf("%-34s no samples\n", what);
    return;
  }
  const stats::Summary s = stats::summarize(std::move(us));
  std::printf("%-34s n=%zu p50 %8.1f us  p99 %8.1f us  p99.9 %8.1f us  max %8.1f us\n", what,
              s.count, s.p50, s.p99, s.p999, s.max);
}

double arg(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  return fallback;
}

void model_cost() {
  link::ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = 0.020;
  c.jitter.kind = link::JitterKind::kNormal;
  c.jitter.a = 0.002;
  c.loss.kind = link::LossKind::kGilbertElliott;
  c.loss.p_good_to_bad = 0.01;
  c.loss.p_bad_to_good = 0.2;
  c.duplicate_p = 0.01;
  c.reorder_p = 0.01;
  c.reorder_extra_delay_s = 0.003;
  link::ImpairmentModel<msgs::Reference> model(c, 0);
  msgs::Reference r, out;
  const int n = 1000000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    const TimeNs t = static_cast<TimeNs>(k) * 1000000;
    r.header.sequence_number = k;
    model.offer(r, t);
    while (model.pop_due(t, out)) {
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("pure model (all features, Reference): %.0f ns per offer+pop, %zu in flight\n",
              s / n * 1e9, model.in_flight());
}

// Same 1 ns slack as the release thread, so the producer's own tick lateness is the
// machine's clock_nanosleep floor to compare the release lateness with; SCHED_FIFO when asked.
void prepare_producer_thread(int fifo) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (fifo > 0) {
    sched_param param{};
    param.sched_priority = fifo;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0)
      std::fprintf(stderr, "producer: SCHED_FIFO not permitted\n");
  }
}

// n samples at the period, each stamped when its absolute-time sleep returned. Returns how
// late each tick woke [us].
std::vector<double> produce(link::ImpairedPublisher<msgs::Reference>& pub, std::size_t n, TimeNs period_ns) {
  std::vector<double> tick_late_us;
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  TimeNs next_ns = next.tv_sec * 1000000000LL + next.tv_nsec;
  msgs::Reference r;
  for (std::size_t k = 0; k < n; ++k) {
    next_ns += period_ns;
    next.tv_sec = next_ns / 1000000000LL;
    next.tv_nsec = next_ns % 1000000000LL;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) != 0) {
    }
    const TimeNs now = link::monotonic_now_ns();
    tick_late_us.push_back((now - next_ns) * 1e-3);
    r.header.sequence_number = k;
    r.header.stamp_ns = now;
    pub.publish(r);
  }
  return tick_late_us;
}

void report(const std::vector<double>& tick_late_us, const std::vector<TimeNs>& release_ns,
            const std::vector<TimeNs>& published_ns, const std::vector<TimeNs>& arrived_ns) {
  std::vector<double> release_late_us, e2e_late_us;
  for (std::size_t k = 0; k < release_ns.size(); ++k) {
    if (published_ns[k] == 0) continue;
    release_late_us.push_back((published_ns[k] - release_ns[k]) * 1e-3);
    if (arrived_ns[k] != 0) e2e_late_us.push_back((arrived_ns[k] - release_ns[k]) * 1e-3);
  }
  print_percentiles("producer clock_nanosleep lateness", tick_late_us);
  print_percentiles("release lateness (publish call)", release_late_us);
  print_percentiles("end-to-end lateness (sub handler)", e2e_late_us);
}

// A constant delay, with uniform jitter when jitter_ms > 0.
link::ImpairmentConfig delay_config(double delay_ms, double jitter_ms) {
  link::ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = delay_ms * 1e-3;
  if (jitter_ms > 0) {
    c.jitter.kind = link::JitterKind::kUniform;
    c.jitter.a = jitter_ms * 1e-3;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = arg(argc, argv, "--seconds", 10.0);
  const double delay_ms = arg(argc, argv, "--delay-ms", 20.0);
  const double jitter_ms = arg(argc, argv, "--jitter-ms", 0.0);
  const double rate_hz = arg(argc, argv, "--rate-hz", 1000.0);
  const int fifo = static_cast<int>(arg(argc, argv, "--fifo", 0));
  const auto n = static_cast<std::size_t>(seconds * rate_hz);
  const TimeNs period_ns = static_cast<TimeNs>(1e9 / rate_hz);

  model_cost();

  auto participant = transport::make_participant(transport::inproc_config(200));

  std::vector<TimeNs> release_ns(n, 0), published_ns(n, 0), arrived_ns(n, 0);
  std::atomic<transport::Subscriber<msgs::Reference>*> sub_ptr{nullptr};
  auto on_event = [&](const transport::Event& e) {
    auto* s = sub_ptr.load();
    if (e.kind != transport::EventKind::kDataAvailable || !s) return;
    const TimeNs now = link::monotonic_now_ns();
    msgs::Reference r;
    while (s->take(r))
      if (r.header.sequence_number < n) arrived_ns[r.header.sequence_number] = now;
  };
  auto sub = participant->create_subscriber<msgs::Reference>("bench", transport::high_rate_qos(),
                                                              on_event);
  sub_ptr = sub.get();

  const link::ImpairmentConfig c = delay_config(delay_ms, jitter_ms);
  auto observer = [&](const link::ReleaseInfo& info, TimeNs published) {
    if (info.offer_index < n) {
      release_ns[info.offer_index] = info.release_ns;
      published_ns[info.offer_index] = published;
    }
  };
  std::vector<double> tick_late_us;
  tick_late_us.reserve(n);
  {
    link::ImpairedPublisher<msgs::Reference> pub(
        participant->create_publisher<msgs::Reference>("bench", transport::high_rate_qos()), c,
        link::ReleaseThreadOptions{fifo}, observer);
    std::printf("run: %zu samples at %.0f Hz, delay %.1f ms, uniform jitter %.1f ms, "
                "SCHED_FIFO %d\n", n, rate_hz, delay_ms, jitter_ms, fifo);
    prepare_producer_thread(fifo);
    tick_late_us = produce(pub, n, period_ns);
    std::this_thread::sleep_for(std::chrono::duration<double>(c.delay_s + 3 * jitter_ms * 1e-3 + 0.1));
    const auto stats = pub.release_stats();
    std::printf("released %llu, publish failed %llu, still in flight %zu\n",
                static_cast<unsigned long long>(stats.released),
                static_cast<unsigned long long>(stats.publish_failed), pub.in_flight());
  }
  sub_ptr = nullptr;

  report(tick_late_us, release_ns, published_ns, arrived_ns);
  return 0;
}
