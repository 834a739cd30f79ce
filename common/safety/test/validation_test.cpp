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

TEST(Validation, SequenceMustIncreasePerWriter) {
  ReferenceValidator v(3, ReferenceLimits{});
  EXPECT_EQ(v.validate(good_reference(5), 100), Verdict::kAccepted);
  EXPECT_EQ(v.validate(good_reference(5), 100), Verdict::kStaleSequence);  // duplicate
  EXPECT_EQ(v.validate(good_reference(4), 100), Verdict::kStaleSequence);  // old
  EXPECT_EQ(v.validate(good_reference(6), 100), Verdict::kAccepted);
  // A restarted peer is a new writer and starts again at 1.
  EXPECT_EQ(v.validate(good_reference(1), 200), Verdict::kAccepted);
  EXPECT_EQ(v.counters().accepted(), 3u);
  EXPECT_EQ(v.counters().rejected(), 2u);
  EXPECT_EQ(v.counters().summary(),
            "accepted=3 wrong_vehicle=0 non_finite=0 out_of_range=0 bad_quaternion=0 bad_mode=0 "
            "stale_sequence=2");
}

TEST(Validation, RejectedContentDoesNotAdvanceTheSequence) {
  ReferenceValidator v(3, ReferenceLimits{});
  auto bad = good_reference(100);
  bad.v_ref_S[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(v.validate(bad, 1), Verdict::kNonFinite);
  // Had the bad sample's sequence been remembered, this would be refused as stale.
  EXPECT_EQ(v.validate(good_reference(2), 1), Verdict::kAccepted);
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
