// CDR of the bounded strings and sequences behind the Foxglove types: exact layout of a
// small FrameTransforms (checked byte by byte against the CDR rules), round trips, and the
// decoder refusing what does not fit the fixed capacities. tests/live checks the same bytes
// with Foxglove's own decoder.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "log/cdr.hpp"
#include "log/recorder.hpp"

namespace teleop::log {
namespace {

namespace fg = foxglove;

std::vector<std::uint8_t> encode(const fg::FrameTransforms& m) {
  std::vector<std::uint8_t> out(1024);
  out.resize(cdr::encode(m, out.data(), out.size()));
  return out;
}

fg::FrameTransform transform(std::string_view parent, std::string_view child) {
  fg::FrameTransform t;
  t.timestamp = {3, 4};
  t.parent_frame_id = parent;
  t.child_frame_id = child;
  t.translation = {1.5, -2.0, 0.25};
  t.rotation = {0.0, 0.0, 0.6, 0.8};
  return t;
}

TEST(FoxgloveCdr, FrameTransformsLayout) {
  fg::FrameTransforms m;
  *m.transforms.push() = transform("W", "S");
  const auto bytes = encode(m);
  // body offsets (after the 4-byte header): count@0, sec@4, nsec@8, "W"(len 2)@12..17,
  // pad to 4 -> "S"(len 2)@20..25, pad to 8 -> translation@32, rotation@56, end 88.
  ASSERT_EQ(bytes.size(), 4u + 88u);
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + 4 + at, 4);
    return v;
  };
  auto f64 = [&](std::size_t at) {
    double v;
    std::memcpy(&v, bytes.data() + 4 + at, 8);
    return v;
  };
  EXPECT_EQ(u32(0), 1u);
  EXPECT_EQ(u32(4), 3u);
  EXPECT_EQ(u32(8), 4u);
  EXPECT_EQ(u32(12), 2u);
  EXPECT_EQ(bytes[4 + 16], 'W');
  EXPECT_EQ(bytes[4 + 17], 0);
  EXPECT_EQ(u32(20), 2u);
  EXPECT_EQ(bytes[4 + 24], 'S');
  EXPECT_EQ(f64(32), 1.5);
  EXPECT_EQ(f64(48), 0.25);
  EXPECT_EQ(f64(72), 0.6);
  EXPECT_EQ(f64(80), 0.8);
}

TEST(FoxgloveCdr, SceneUpdateRoundTrips) {
  fg::SceneUpdate u;
  fg::SceneEntity* e = u.entities.push();
  e->frame_id.assign("S");
  e->id.assign("contact_force");
  e->frame_locked = true;
  fg::ArrowPrimitive* a = e->arrows.push();
  a->shaft_length = 0.4;
  a->color = {0.9, 0.2, 0.1, 1.0};
  std::uint8_t buffer[Recorder::kSlotPayload];
  const std::size_t size = cdr::encode(u, buffer, sizeof buffer);
  ASSERT_GT(size, 0u);
  fg::SceneUpdate back;
  std::string error;
  ASSERT_TRUE(cdr::decode(buffer, size, back, error)) << error;
  ASSERT_EQ(back.entities.size, 1u);
  EXPECT_EQ(back.entities.items[0].id.view(), "contact_force");
  EXPECT_EQ(back.entities.items[0].frame_id.view(), "S");
  EXPECT_TRUE(back.entities.items[0].frame_locked);
  ASSERT_EQ(back.entities.items[0].arrows.size, 1u);
  EXPECT_EQ(back.entities.items[0].arrows.items[0].shaft_length, 0.4);
  EXPECT_EQ(back.entities.items[0].cubes.size, 0u);
}

TEST(FoxgloveCdr, LargestSampleOfEachTypeFitsARingSlot) {
  EXPECT_LE(cdr::encoded_size<fg::FrameTransforms>(), Recorder::kSlotPayload);
  EXPECT_LE(cdr::encoded_size<fg::SceneUpdate>(), Recorder::kSlotPayload);
  EXPECT_LE(cdr::encoded_size<fg::PoseInFrame>(), Recorder::kSlotPayload);
  // A full FrameTransforms is larger than an empty one: capacities count.
  EXPECT_GT(cdr::encoded_size<fg::FrameTransforms>(), 4u * 80u);
}

TEST(FoxgloveCdr, NamesLongerThanTheCapacityAreCut) {
  fg::FrameId id("a_frame_name_longer_than_fifteen");
  EXPECT_EQ(id.view(), "a_frame_name_lo");
}

// One row per malformed payload, the decoder's message beside it.
TEST(FoxgloveCdr, RefusesWhatDoesNotFitTheCapacities) {
  fg::FrameTransforms m;
  *m.transforms.push() = transform("W", "S");
  const auto good = encode(m);
  struct Case {
    std::size_t at;        // body offset of the uint32 to overwrite
    std::uint32_t value;
    const char* error;
  };
  const Case cases[] = {
      {0, 5, "sequence longer than this type holds (field 'transforms') at payload byte 4"},
      {12, 0, "string length (with NUL) is 0 or over the capacity (field 'parent_frame_id') at payload byte 16"},
      {12, 17, "string length (with NUL) is 0 or over the capacity (field 'parent_frame_id') at payload byte 16"},
  };
  for (const auto& c : cases) {
    auto bad = good;
    std::memcpy(bad.data() + 4 + c.at, &c.value, 4);
    fg::FrameTransforms out;
    std::string error;
    EXPECT_FALSE(cdr::decode(bad.data(), bad.size(), out, error));
    EXPECT_EQ(error, c.error);
  }
  auto unterminated = good;
  unterminated[4 + 17] = 'x';
  fg::FrameTransforms out;
  std::string error;
  EXPECT_FALSE(cdr::decode(unterminated.data(), unterminated.size(), out, error));
  EXPECT_EQ(error, "string is not NUL-terminated (field 'parent_frame_id') at payload byte 21");
}

TEST(FoxgloveCdr, AnEmptyOnlySequenceWithElementsIsRefused) {
  fg::SceneUpdate u;
  std::uint8_t buffer[64];
  const std::size_t size = cdr::encode(u, buffer, sizeof buffer);
  ASSERT_EQ(size, 4u + 8u);  // deletions count, entities count
  buffer[4] = 1;             // one deletion: this project never sends or accepts any
  fg::SceneUpdate out;
  std::string error;
  EXPECT_FALSE(cdr::decode(buffer, size, out, error));
  EXPECT_EQ(error, "sequence this type keeps empty has elements (field 'deletions') at payload byte 4");
}

}  // namespace
}  // namespace teleop::log
