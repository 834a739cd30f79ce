#include <gtest/gtest.h>

#include <limits>

#include "safety/validation.hpp"

namespace teleop::safety {
namespace {

msgs::Reference good_reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {3, seq, 1000};
  r.p_ref_W = {1, 2, 3};
  r.v_ref_S = {0.5, 0, 0};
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
  r.v_ref_S[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.w_ref_S[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.passivity_energy_J = std::numeric_limits<double>::quiet_NaN();  // found by fuzzing
  EXPECT_EQ(check(r, 3, lim), Verdict::kNonFinite);
  r = good_reference(1);
  r.v_ref_S[0] = 1e6;
  EXPECT_EQ(check(r, 3, lim), Verdict::kOutOfRange);
  r = good_reference(1);
  r.p_ref_W[2] = -2000;
  EXPECT_EQ(check(r, 3, lim), Verdict::kOutOfRange);
  r = good_reference(1);
  r.q_W_Sref = {2, 0, 0, 0};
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
            "stale_sequence=2 foreign_writer=0");
}

TEST(Validation, RejectedContentDoesNotAdvanceTheSequence) {
  ReferenceValidator v(3, ReferenceLimits{});
  auto bad = good_reference(100);
  bad.v_ref_S[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(v.validate(bad, 1, 0), Verdict::kNonFinite);
  // Had the bad sample's sequence been remembered, this would be refused as stale.
  EXPECT_EQ(v.validate(good_reference(2), 1, kMs), Verdict::kAccepted);
}

TEST(Validation, ASecondWriterIsRefusedWhileTheSessionWriterIsAlive) {
  ReferenceValidator v(3, ReferenceLimits{}, 250 * kMs);
  EXPECT_EQ(v.validate(good_reference(10), 1, 0), Verdict::kAccepted);  // writer 1 holds the session
  // Writer 2, valid content and a higher sequence, interleaved with writer 1 at 1 kHz: refused.
  for (int k = 1; k <= 400; ++k) {
    EXPECT_EQ(v.validate(good_reference(1000 + k), 2, k * kMs), Verdict::kForeignWriter) << k;
    EXPECT_EQ(v.validate(good_reference(10 + k), 1, k * kMs), Verdict::kAccepted) << k;
  }
  // Its duplicates are stale first (sequence is tracked per writer), not foreign.
  EXPECT_EQ(v.validate(good_reference(1400), 2, 401 * kMs), Verdict::kStaleSequence);
  // Content is checked before the writer: a foreign writer's bad sample is counted by content.
  auto nan = good_reference(5000);
  nan.p_ref_W[1] = std::numeric_limits<double>::infinity();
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
