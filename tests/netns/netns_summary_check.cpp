// netns_summary_check STATION_SUMMARY.yaml VEHICLE_SUMMARY.yaml: the netns pair's verdict from
// the services' typed exit summaries (--summary), for netns_pair_test.sh. Exit 0 pass, 1 fail
// (one "FAIL: ..." line per unmet check), 2 bad usage or an unreadable summary.
//
// Checks: armed; every stream accepted enough samples (2000 of the 1 kHz streams, 100 of the
// 50 Hz state over the ~6 s push); nothing rejected as invalid (content, sequence, session);
// late samples (a stall's backlog, safety::LateFilter) only as many as the receiving loop
// missed cycles, plus 100: one stall of the path between the hosts (the veth's softirq)
// delivers at most its own length in 1 kHz samples, and the watchdog holds after 100 ms of it;
// contact of >= 3 N at both ends (the push is 6 N).
#include <cstdio>
#include <exception>
#include <string>

#include "summary.hpp"

namespace {

using teleop::runtime::InboxCounts;
using teleop::safety::Verdict;

int failures = 0;
void check(bool ok, const std::string& what) {
  if (ok) return;
  std::printf("FAIL: %s\n", what.c_str());
  ++failures;
}

void check_stream(const char* name, const InboxCounts& c, std::uint64_t min_accepted, std::uint64_t missed_cycles) {
  const std::uint64_t late = c.rejected(Verdict::kLate);
  std::printf("%s: accepted=%llu rejected_invalid=%llu late=%llu (%s)\n", name,
              static_cast<unsigned long long>(c.accepted()), static_cast<unsigned long long>(c.rejected_invalid()),
              static_cast<unsigned long long>(late), c.summary().c_str());
  check(c.accepted() >= min_accepted,
        std::string(name) + ": only " + std::to_string(c.accepted()) + " accepted (expected >= " +
            std::to_string(min_accepted) + ")");
  check(c.rejected_invalid() == 0, std::string(name) + ": " + std::to_string(c.rejected_invalid()) +
                                       " rejected as invalid: " + c.summary());
  check(late <= missed_cycles + 100, std::string(name) + ": " + std::to_string(late) +
                                         " late, more than a stall explains (receiving loop missed " +
                                         std::to_string(missed_cycles) + " cycles)");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s STATION_SUMMARY.yaml VEHICLE_SUMMARY.yaml\n", argv[0]);
    return 2;
  }
  teleop::service::StationSummary st;
  teleop::service::VehicleSummary ve;
  try {
    st = teleop::service::read_station_summary(argv[1]);
    ve = teleop::service::read_vehicle_summary(argv[2]);
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 2;
  }
  check_stream("station feedback", st.feedback, 2000, st.loop.missed);
  check_stream("station vehicle_state", st.state, 100, st.loop.missed);
  check_stream("vehicle reference", ve.reference, 2000, ve.loop.missed);
  check(st.arms >= 1, "the station never armed");
  std::printf("station: arms=%llu, max |f_contact| = %.2f N; vehicle: max |f_contact| = %.2f N\n",
              static_cast<unsigned long long>(st.arms), st.max_contact_force_N, ve.max_contact_force_N);
  check(st.max_contact_force_N >= 3.0, "station: max contact force < 3 N (no contact reached)");
  check(ve.max_contact_force_N >= 3.0, "vehicle: max contact force < 3 N (no contact reached)");
  return failures ? 1 : 0;
}
