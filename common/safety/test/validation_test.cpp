#include <gtest/gtest.h>

#include <limits>

#include "safety/validation.hpp"

namespace teleop::safety {
namespace {

msgs::Reference good_reference(std::uint64_t seq, std::int64_t stamp_ns = 1000) {
  msgs::Reference r;
  r.header = {3, seq, stamp_ns};
  r.p_WSref = {1, 2, 3};
  r.v_ref_Sref = {0.5, 0, 0};
  r.mode = msgs::Mode::kTrack;
  return r;
}

TEST(Validation, AcceptsAGoodReference) {
  EXPECT_EQ(check(good_reference(1), 3, ReferenceLimits{}), Verdict::kAccepted);
}

TEST(Validation, RejectsEachKindOfBadReference) {
  const ReferenceLimits lim;
  auto r = good_reference(1);
  EXPECT_EQ(check(r, 4, lim), Verdict::kWrongVehicle);
  r.v_ref_Sref[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.w_ref_Sref[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.passivity_energy_J = std::numeric_limits<double>::quiet_NaN();  // found by fuzzing
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.v_ref_Sref[0] = 1e6;
  EXPECT_EQ(check(r, 3, lim), Verdict::kOutOfRange);
  r = good_reference(1);
  r.p_WSref[2] = -2000;
  EXPECT_EQ(check(r, 3, lim), Verdict::kOutOfRange);
  r = good_reference(1);
  r.q_WSref = {2, 0, 0, 0};
  EXPECT_EQ(check(r, 3, lim), Verdict::kBadQuaternion);
  r = good_reference(1);
  r.mode = static_cast<msgs::Mode>(9);
  EXPECT_EQ(check(r, 3, lim), Verdict::kBadMode);
}

TEST(Validation, FeedbackLimitsApplyToForceAndTorqueSeparately) {
  FeedbackLimits lim;
  lim.force_abs_max_N = 50;
  lim.torque_abs_max_Nm = 5;
  msgs::Feedback f;
  f.header.vehicle_id = 1;
  f.wrench_ext_S = {49, 0, 0, 4.9, 0, 0};
  EXPECT_EQ(check(f, 1, lim), Verdict::kAccepted);
  f.wrench_ext_S[3] = 6;  // 6 N m is over the torque limit though under the force limit
  EXPECT_EQ(check(f, 1, lim), Verdict::kOutOfRange);
  f.wrench_ext_S[3] = 0;
  f.passivity_energy_J = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(f, 1, lim), Verdict::kNonFinite);
}

constexpr std::int64_t kMs = 1000000;

TEST(Validation, SequenceMustIncreasePerWriter) {
  ReferenceValidator v(3, ReferenceLimits{});
  EXPECT_EQ(v.validate(good_reference(5), 100, 0), Verdict::kAccepted);
  EXPECT_EQ(v.validate(good_reference(5), 100, 1 * kMs), Verdict::kStaleSequence);  // duplicate
  EXPECT_EQ(v.validate(good_reference(4), 100, 2 * kMs), Verdict::kStaleSequence);  // old
  EXPECT_EQ(v.validate(good_reference(6), 100, 3 * kMs), Verdict::kAccepted);
  // A restarted peer is a new writer and starts again at 1, once the old one has gone silent.
  EXPECT_EQ(v.validate(good_reference(1), 200, 300 * kMs), Verdict::kAccepted);
  EXPECT_EQ(v.counters().accepted(), 3u);
  EXPECT_EQ(v.counters().rejected(), 2u);
  EXPECT_EQ(v.session().sessions(), 2u);
  EXPECT_EQ(v.counters().summary(),
            "accepted=3 wrong_vehicle=0 non_finite=0 out_of_range=0 bad_quaternion=0 bad_mode=0 "
            "stale_sequence=2 foreign_writer=0 late=0");
}

TEST(Validation, RejectedContentDoesNotAdvanceTheSequence) {
  ReferenceValidator v(3, ReferenceLimits{});
  auto bad = good_reference(100);
  bad.v_ref_Sref[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(v.validate(bad, 1, 0), Verdict::kNonFinite);
  // Had the bad sample's sequence been remembered, this would be refused as stale.
  EXPECT_EQ(v.validate(good_reference(2), 1, kMs), Verdict::kAccepted);
}

TEST(Validation, ASecondWriterIsRefusedWhileTheSessionWriterIsAlive) {
  ReferenceValidator v(3, ReferenceLimits{}, {250 * kMs});
  EXPECT_EQ(v.validate(good_reference(10), 1, 0), Verdict::kAccepted);  // writer 1 holds the session
  // Writer 2, valid content and a higher sequence, interleaved with writer 1 at 1 kHz: refused.
  for (int k = 1; k <= 400; ++k) {
    EXPECT_EQ(v.validate(good_reference(1000 + k, k * kMs), 2, k * kMs), Verdict::kForeignWriter) << k;
    EXPECT_EQ(v.validate(good_reference(10 + k, k * kMs), 1, k * kMs), Verdict::kAccepted) << k;
  }
  // Its duplicates are stale first (sequence is tracked per writer), not foreign.
  EXPECT_EQ(v.validate(good_reference(1400), 2, 401 * kMs), Verdict::kStaleSequence);
  // Content is checked before the writer: a foreign writer's bad sample is counted by content.
  auto nan = good_reference(5000);
  nan.p_WSref[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(v.validate(nan, 2, 402 * kMs), Verdict::kNonFinite);
  // Rejected samples of the session writer do not keep the session alive; only accepted ones.
  EXPECT_EQ(v.validate(good_reference(410), 1, 500 * kMs), Verdict::kStaleSequence);
  // Writer 1 was last accepted at 400 ms: at 650 ms (exactly 250 ms) it still holds ...
  EXPECT_EQ(v.validate(good_reference(5001), 2, 650 * kMs), Verdict::kForeignWriter);
  // ... and 1 ns later writer 2 takes the session over; now writer 1 is the foreign one.
  EXPECT_EQ(v.validate(good_reference(5002), 2, 650 * kMs + 1), Verdict::kAccepted);
  EXPECT_EQ(v.validate(good_reference(411), 1, 651 * kMs), Verdict::kForeignWriter);
  EXPECT_EQ(v.session().sessions(), 2u);
  EXPECT_EQ(v.counters().by_verdict[static_cast<std::size_t>(Verdict::kForeignWriter)], 402u);
}

// A writer whose clock reads `offset_ns` against ours (any value: no clock synchronisation);
// at(t) is its next sample, sent at our time t.
struct Sender {
  std::int64_t offset_ns = 0;
  std::uint64_t seq = 0;
  msgs::Reference at(std::int64_t sent_ns) { return good_reference(++seq, sent_ns + offset_ns); }
};

TEST(LateFilter, ABacklogOlderThanTheWatchdogIsLateAndFreshSamplesPassAgain) {
  ReferenceValidator v(3, ReferenceLimits{}, {250 * kMs, 100 * kMs});
  Sender s{-7'000'000 * kMs};  // the sender's clock is 7000 s behind ours
  constexpr std::int64_t kLinkNs = 2 * kMs;
  for (std::int64_t t = 0; t < 100; ++t) ASSERT_EQ(v.validate(s.at(t * kMs), 1, t * kMs + kLinkNs), Verdict::kAccepted);
  // We stall from 100 ms to 1000 ms; what was sent meanwhile arrives in one burst at 1000 ms.
  int late = 0, accepted = 0;
  for (std::int64_t t = 100; t < 1000; ++t) {
    const Verdict got = v.validate(s.at(t * kMs), 1, 1000 * kMs);
    // Waited 1000 - t ms, against 2 ms before: late exactly when that is 100 ms more.
    EXPECT_EQ(got, (1000 - t) - 2 > 100 ? Verdict::kLate : Verdict::kAccepted) << "sent at " << t << " ms";
    (got == Verdict::kLate ? late : accepted)++;
  }
  EXPECT_EQ(late, 798);      // sent at 100 .. 897 ms
  EXPECT_EQ(accepted, 102);  // sent at 898 .. 999 ms: they waited <= 102 ms
  for (std::int64_t t = 1000; t < 1100; ++t)
    ASSERT_EQ(v.validate(s.at(t * kMs), 1, t * kMs + kLinkNs), Verdict::kAccepted) << t;
  EXPECT_EQ(v.counters().by_verdict[static_cast<std::size_t>(Verdict::kLate)], 798u);
}

TEST(LateFilter, AConstantDelayOfAnySizeAndJitterBelowTheLimitAreNeverLate) {
  for (const std::int64_t offset : {std::numeric_limits<std::int64_t>::min() / 2, std::int64_t{0},
                                    std::numeric_limits<std::int64_t>::max() / 2}) {
    LateFilter f(100 * kMs);
    for (std::int64_t t = 0; t < 20000; ++t) {
      const std::int64_t jitter = (t * 7919) % (100 * kMs + 1);  // 0 .. 100 ms
      ASSERT_FALSE(f.late(1, t * kMs + offset, t * kMs + 1500 * kMs + jitter)) << t;  // 1.5 s link
    }
  }
}

TEST(LateFilter, ADelayThatRisesForGoodIsRefusedUntilTheWindowForgetsTheOldOne) {
  LateFilter f(100 * kMs);
  for (std::int64_t t = 0; t < 2000; ++t) ASSERT_FALSE(f.late(1, t * kMs, t * kMs));
  // From 2 s on every sample waits 300 ms more (a new route). The delays received in second 1
  // stay in the window (the current whole second and the 7 before it) until 9 s.
  for (std::int64_t t = 2000; t < 8700; ++t) ASSERT_TRUE(f.late(1, t * kMs, t * kMs + 300 * kMs)) << t;
  EXPECT_FALSE(f.late(1, 8700 * kMs, 9000 * kMs));
  EXPECT_FALSE(f.late(1, 8701 * kMs, 9001 * kMs));
}

TEST(LateFilter, AStampThatGoesBackIsAClockJumpNotADelay) {
  LateFilter f(100 * kMs);
  constexpr std::int64_t kHour = 3'600'000 * kMs;
  for (std::int64_t t = 0; t < 1000; ++t) ASSERT_FALSE(f.late(1, t * kMs, t * kMs));
  for (std::int64_t t = 1000; t < 2000; ++t) ASSERT_FALSE(f.late(1, t * kMs + kHour, t * kMs)) << "+1 h, " << t;
  for (std::int64_t t = 2000; t < 3000; ++t) ASSERT_FALSE(f.late(1, t * kMs, t * kMs)) << "back, " << t;
  // A backlog after it is still seen: its stamps rise.
  EXPECT_TRUE(f.late(1, 3000 * kMs, 3500 * kMs));
}

TEST(LateFilter, ANewWriterOrALongSilenceStartsANewWindow) {
  LateFilter f(100 * kMs);
  for (std::int64_t t = 0; t < 100; ++t) ASSERT_FALSE(f.late(1, t * kMs, t * kMs));
  EXPECT_FALSE(f.late(2, 0, 200 * kMs)) << "another host's clock: its own window";
  EXPECT_FALSE(f.late(2, kMs, 201 * kMs));
  EXPECT_TRUE(f.late(2, 2 * kMs, 400 * kMs));
  // Silent for the whole window (8 s): what comes then has nothing to be compared with.
  EXPECT_FALSE(f.late(2, 3 * kMs, 9000 * kMs));
}

TEST(LateFilter, LateSamplesDoNotKeepTheSessionAlive) {
  ReferenceValidator v(3, ReferenceLimits{}, {250 * kMs, 100 * kMs});
  ASSERT_EQ(v.validate(good_reference(1, 0), 1, 0), Verdict::kAccepted);
  // Writer 1 is heard only through a backlog 500 ms old.
  for (std::uint64_t k = 2; k <= 100; ++k)
    ASSERT_EQ(v.validate(good_reference(k, static_cast<std::int64_t>(k) * kMs), 1, 500 * kMs + k * kMs), Verdict::kLate);
  // Last accepted at 0: writer 2 is heard after 250 ms.
  EXPECT_EQ(v.validate(good_reference(1, 0), 2, 600 * kMs), Verdict::kAccepted);
  EXPECT_EQ(v.session().sessions(), 2u);
}

TEST(Validation, TheSessionWriterResumesAfterAnySilence) {
  // An outage of the session's own writer is no handover: it is admitted again afterwards.
  WriterSession s(100 * kMs);
  EXPECT_TRUE(s.admit(7, 0));
  EXPECT_TRUE(s.admit(7, 5000 * kMs));
  EXPECT_EQ(s.sessions(), 1u);
  EXPECT_FALSE(s.admit(8, 5100 * kMs));
  EXPECT_TRUE(s.admit(8, 5100 * kMs + 1));
  EXPECT_EQ(s.sessions(), 2u);
}

TEST(Validation, TrackerRecyclesTheLeastRecentlyUsedWriter) {
  SequenceTracker t;
  for (std::uint64_t w = 1; w <= 8; ++w) EXPECT_TRUE(t.accept(w, 10));
  EXPECT_TRUE(t.accept(1, 11));  // writer 1 is now the most recent
  EXPECT_TRUE(t.accept(9, 1));   // evicts writer 2 (least recent)
  EXPECT_FALSE(t.accept(1, 11));
  EXPECT_TRUE(t.accept(2, 1));   // writer 2 was forgotten: treated as new
}

}  // namespace
}  // namespace teleop::safety
