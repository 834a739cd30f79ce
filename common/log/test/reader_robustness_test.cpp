// The reader never crashes on damaged files: truncation at every byte offset of a small file
// and random byte flips give either a clear error naming the byte offset or fewer records,
// and every record delivered is one that was written.
#include "log/reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>

#include "log/recorder.hpp"
#include "temp_dir.hpp"
#include "test_samples.hpp"

namespace teleop::log {
namespace {

std::vector<char> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::vector<char>& bytes, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(size));
}

class ReaderRobustness : public ::testing::Test {
 protected:
  void SetUp() override {
    original_ = dir_.file("small.mcap");
    test::SampleMaker make(11);
    auto rec = Recorder::open(original_);
    auto ch = rec->add_channel<msgs::Ping>("link/ping");
    auto wr = rec->add_channel<signals::ModeSignal>("vehicle/mode");
    for (std::uint64_t i = 1; i <= 12; ++i) {
      pings_.push_back(make.ping(i));
      ASSERT_TRUE(rec->record(ch, pings_.back(), static_cast<std::int64_t>(i), 0));
      if (i % 4 == 0) {
        modes_.push_back(make.mode());
        ASSERT_TRUE(rec->record(wr, modes_.back(), static_cast<std::int64_t>(i), 0));
      }
    }
    ASSERT_TRUE(rec->close());
    bytes_ = slurp(original_);
  }

  // Reads `path` fully; returns the decoded pings, or an error message.
  bool read_all(const std::string& path, std::vector<msgs::Ping>& pings, std::string& error,
                FileSummary* summary = nullptr) {
    try {
      Reader reader(path);
      reader.for_each_message([&](const MessageView& m) {
        if (m.channel.topic == "link/ping") pings.push_back(m.decode<msgs::Ping>());
        if (m.channel.topic == "vehicle/mode") m.decode<signals::ModeSignal>();
      });
      if (summary) *summary = reader.summary();
      return true;
    } catch (const std::runtime_error& e) {
      error = e.what();
      return false;
    }
  }

  test::TempDir dir_{true};
  std::string original_;
  std::vector<char> bytes_;
  std::vector<msgs::Ping> pings_;
  std::vector<signals::ModeSignal> modes_;
};

TEST_F(ReaderRobustness, TruncationAtEveryByteOffset) {
  // A small file: ~1.5 KB of records plus both IDL texts twice (data section and summary).
  ASSERT_GT(bytes_.size(), 1000u);
  ASSERT_LT(bytes_.size(), 20000u);
  const std::string cut = dir_.file("cut.mcap");
  std::size_t previous_count = 0;
  for (std::size_t size = 0; size < bytes_.size(); ++size) {
    spit(cut, bytes_, size);
    std::vector<msgs::Ping> pings;
    std::string error;
    FileSummary s;
    if (!read_all(cut, pings, error, &s)) {
      // Only files too short for the magic may be refused: any longer prefix is a torn file.
      EXPECT_LT(size, 8u) << error;
      EXPECT_NE(error.find("at byte offset"), std::string::npos) << error;
      continue;
    }
    EXPECT_TRUE(s.torn_tail) << "cut at " << size;
    EXPECT_FALSE(s.complete);
    EXPECT_LE(s.valid_end, size);
    ASSERT_LE(pings.size(), pings_.size());
    for (std::size_t i = 0; i < pings.size(); ++i) EXPECT_EQ(pings[i], pings_[i]) << size;
    EXPECT_GE(pings.size(), previous_count) << "a longer prefix lost records at " << size;
    previous_count = pings.size();
  }
  EXPECT_EQ(previous_count, pings_.size());  // the data section was complete before the summary
}

TEST_F(ReaderRobustness, RandomByteFlipsGiveAClearErrorOrFewerRecords) {
  const std::string flipped = dir_.file("flipped.mcap");
  std::mt19937 rng(2024);
  int errors = 0, clean = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::vector<char> copy = bytes_;
    const int flips = 1 + trial % 4;
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = rng() % copy.size();
      copy[at] = static_cast<char>(copy[at] ^ static_cast<char>(1 + rng() % 255));
    }
    spit(flipped, copy, copy.size());
    std::vector<msgs::Ping> pings;
    std::string error;
    if (read_all(flipped, pings, error)) {
      ++clean;
      EXPECT_LE(pings.size(), pings_.size() + 4);  // a flipped length may not invent many
    } else {
      ++errors;
      EXPECT_NE(error.find(flipped + ": "), std::string::npos) << error;
      EXPECT_NE(error.find("byte offset"), std::string::npos) << error;
    }
  }
  // The CRCs catch flips in the payloads of a complete file: most trials must be refused.
  EXPECT_GT(errors, 1000);
  RecordProperty("clean_reads", clean);
}

TEST_F(ReaderRobustness, CorruptLengthIsRefusedWithoutAllocating) {
  // The first channel record's length set to 2^62: larger than the file, so it reads as a
  // torn record, delivering nothing and allocating nothing.
  std::vector<char> copy = bytes_;
  std::size_t at = 8;  // after magic: Header
  auto length_at = [&](std::size_t off) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(copy[off + 1 + i])} << (8 * i);
    return v;
  };
  at += 9 + length_at(at);  // first record after the header (a Schema)
  copy[at + 8] = 0x40;      // top byte of the length
  const std::string path = dir_.file("huge.mcap");
  spit(path, copy, copy.size());
  std::vector<msgs::Ping> pings;
  std::string error;
  FileSummary s;
  ASSERT_TRUE(read_all(path, pings, error, &s)) << error;
  EXPECT_TRUE(s.torn_tail);
  EXPECT_EQ(s.valid_end, at);
  EXPECT_TRUE(pings.empty());
}

TEST_F(ReaderRobustness, GarbageAndNonMcapFilesAreNamedErrors) {
  const std::string path = dir_.file("text.mcap");
  std::vector<char> text(100, 'x');
  spit(path, text, text.size());
  try {
    Reader reader(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": not an MCAP file (bad magic) at byte offset 0");
  }
  // A message on a channel that was never defined.
  std::vector<char> copy = bytes_;
  spit(path, copy, copy.size());
  Reader probe(path);
  std::uint64_t first_message = 0;
  probe.for_each_message([&](const MessageView& m) {
    if (first_message == 0) first_message = m.offset;
  });
  copy[first_message + 9] = 0x77;  // channel id low byte
  spit(path, copy, copy.size());
  std::vector<msgs::Ping> pings;
  std::string error;
  EXPECT_FALSE(read_all(path, pings, error));
  EXPECT_EQ(error, path + ": message on unknown channel 119 at byte offset " +
                       std::to_string(first_message));
}

TEST(ReaderMissingFile, NamesTheFile) {
  try {
    Reader reader("/nonexistent/teleop.mcap");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/teleop.mcap: cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace teleop::log
