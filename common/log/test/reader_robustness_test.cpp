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
  ASSERT_LT(bytes_.size(), 25000u);  // keeps the every-offset loop (quadratic in the size) short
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
}

// Damaged chunks: each forged fault gives an error naming the fault and the chunk's offset.
class ChunkFaults : public ::testing::Test {
 protected:
  // A two-channel file with one chunk; returns its bytes and the chunk's file offset.
  std::vector<char> make(mcap::Compression compression, std::uint64_t& chunk) {
    const std::string path = dir_.file("chunk.mcap");
    RecorderOptions options;
    options.compression = compression;
    test::SampleMaker make(3);
    {
      auto rec = Recorder::open(path, options);
      auto ping = rec->add_channel<msgs::Ping>("link/ping");
      auto mode = rec->add_channel<signals::ModeSignal>("vehicle/mode");
      for (std::int64_t i = 1; i <= 20; ++i) {
        EXPECT_TRUE(rec->record(ping, make.ping(static_cast<std::uint64_t>(i)), i, i));
        EXPECT_TRUE(rec->record(mode, make.mode(), i, i));
      }
      EXPECT_TRUE(rec->close());
    }
    Reader reader(path);
    reader.for_each_message([&](const MessageView& m) { chunk = m.offset; });
    EXPECT_EQ(reader.summary().chunk_count, 1u);
    return slurp(path);
  }
  // Reads the forged bytes; returns the error ("" if none).
  std::string read(const std::vector<char>& bytes) {
    const std::string path = dir_.file("forged.mcap");
    spit(path, bytes, bytes.size());
    try {
      Reader reader(path);
      reader.for_each_message([](const MessageView&) {});
      return "";
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).substr(path.size() + 2);  // without "<path>: "
    }
  }
  static void put_u64(std::vector<char>& b, std::uint64_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = static_cast<char>(v >> (8 * i));
  }
  static std::uint64_t get_u64(const std::vector<char>& b, std::uint64_t at) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
    return v;
  }
  // Chunk layout (spec): prefix 9, start 8, end 8, uncompressed_size 8, crc 4, compression
  // (4 + n), records length 8, records.
  static constexpr std::uint64_t kSize = 9 + 16, kCrc = kSize + 8, kName = kCrc + 4;
  static std::uint64_t records_length_at(mcap::Compression c) {
    return kName + 4 + mcap::compression_name(c).size();
  }
  static std::string at(std::uint64_t chunk) { return " at byte offset " + std::to_string(chunk); }

  test::TempDir dir_{true};
};

TEST_F(ChunkFaults, EveryCompressionReadsBack) {
  for (auto c : {mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    std::uint64_t chunk = 0;
    EXPECT_EQ(read(make(c, chunk)), "") << mcap::compression_name(c);
  }
}

TEST_F(ChunkFaults, BadCrcIsNamed) {
  std::uint64_t chunk = 0;
  auto bytes = make(mcap::Compression::kNone, chunk);
  const std::uint64_t records = chunk + records_length_at(mcap::Compression::kNone) + 8;
  bytes[records + 40] ^= 0x10;  // inside the first message's payload
  EXPECT_EQ(read(bytes), "chunk CRC mismatch (uncompressed records)" + at(chunk));
}

TEST_F(ChunkFaults, UnknownCompressionIsNamed) {
  std::uint64_t chunk = 0;
  auto bytes = make(mcap::Compression::kZstd, chunk);
  bytes[chunk + kName + 4 + 3] = 'x';  // "zstx"
  EXPECT_EQ(read(bytes), "chunk compression 'zstx' is not supported (\"\", zstd, lz4)" + at(chunk));
}

TEST_F(ChunkFaults, LyingSizesAreNamed) {
  for (auto c : {mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    SCOPED_TRACE(std::string(mcap::compression_name(c)));
    std::uint64_t chunk = 0;
    const auto good = make(c, chunk);
    const std::uint64_t size = get_u64(good, chunk + kSize);
    auto bytes = good;
    put_u64(bytes, chunk + kSize, size + 1);  // more than the records decompress to
    const std::string more = read(bytes);
    EXPECT_NE(more.find("bytes, the chunk says " + std::to_string(size + 1)), std::string::npos) << more;
    EXPECT_NE(more.find(at(chunk)), std::string::npos) << more;
    bytes = good;
    put_u64(bytes, chunk + kSize, size - 1);  // fewer: the codec must not write past them
    const std::string fewer = read(bytes);
    EXPECT_EQ(fewer.rfind("chunk: ", 0), 0u) << fewer;
    EXPECT_NE(fewer.find(at(chunk)), std::string::npos) << fewer;
    if (c != mcap::Compression::kNone) {
      // Under the record limit but far beyond what the frame declares: refused before the
      // output grows (else every such input would cost a 200 MiB allocation).
      bytes = good;
      put_u64(bytes, chunk + kSize, 200u << 20);
      const std::string claim = read(bytes);
      EXPECT_EQ(claim.rfind("chunk: " + std::string(mcap::compression_name(c)) +
                                ": the chunk says 209715200 bytes from ",
                            0),
                0u)
          << claim;
    }
    bytes = good;
    put_u64(bytes, chunk + kSize, std::uint64_t{1} << 40);  // refused before allocating
    EXPECT_EQ(read(bytes), "chunk uncompressed_size 1099511627776 exceeds the 256 MiB limit" + at(chunk));
    bytes = good;
    const std::uint64_t length_at = chunk + records_length_at(c);
    const std::uint64_t length = get_u64(bytes, length_at);
    put_u64(bytes, length_at, length + 1);
    EXPECT_EQ(read(bytes), "chunk records length " + std::to_string(length + 1) +
                               " but the record holds " + std::to_string(length) + " bytes" + at(chunk));
  }
}

TEST_F(ChunkFaults, DamagedCompressedRecordsAreNamed) {
  for (auto c : {mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    SCOPED_TRACE(std::string(mcap::compression_name(c)));
    std::uint64_t chunk = 0;
    const auto good = make(c, chunk);
    const std::uint64_t records = chunk + records_length_at(c) + 8;
    for (std::uint64_t k = 0; k < get_u64(good, records - 8); k += 7) {
      auto bytes = good;
      bytes[records + k] ^= 0x5A;
      const std::string error = read(bytes);
      // A codec error, or records that decompress but fail the CRC.
      EXPECT_TRUE(error.rfind("chunk: ", 0) == 0 || error.rfind("chunk CRC mismatch", 0) == 0)
          << "flip at " << k << ": " << error;
      EXPECT_NE(error.find(at(chunk)), std::string::npos) << error;
    }
  }
}

TEST_F(ChunkFaults, BadRecordInsideAChunkNamesBothOffsets) {
  std::uint64_t chunk = 0;
  auto bytes = make(mcap::Compression::kNone, chunk);
  for (int i = 0; i < 4; ++i) bytes[chunk + kCrc + i] = 0;  // CRC 0: "not computed"
  const std::uint64_t records = chunk + records_length_at(mcap::Compression::kNone) + 8;
  auto unknown_channel = bytes;
  unknown_channel[records + 9] = 0x77;  // the first message's channel id (low byte)
  EXPECT_EQ(read(unknown_channel), "in the chunk: message on unknown channel 119 at offset 0 of "
                                   "its uncompressed records" + at(chunk));
  auto too_long = bytes;
  put_u64(too_long, records + 1, 1 << 20);  // the first message's length
  EXPECT_EQ(read(too_long), "in the chunk: record length 1048576 runs past the chunk at offset 0 "
                            "of its uncompressed records" + at(chunk));
  auto early = bytes;
  put_u64(early, records + 9 + 6, 0);  // the first message's log time: before the chunk's start
  EXPECT_EQ(read(early), "in the chunk: message log_time 0 outside the chunk's range [1, 20] at "
                         "offset 0 of its uncompressed records" + at(chunk));
}

// Recordings of earlier versions hold Message records directly in the data section (no
// chunks, no summary here): still read, and recover() turns them into indexed files.
TEST(ReaderUnchunked, EarlierUnchunkedFilesAreReadAndRecoveredIntoChunks) {
  test::TempDir dir;
  test::SampleMaker make(5);
  const msgs::Ping pings[] = {make.ping(1), make.ping(2)};
  std::vector<std::uint8_t> f(std::begin(mcap::kMagic), std::end(mcap::kMagic));
  auto record = [&](mcap::Opcode opcode, const std::vector<std::uint8_t>& content) {
    mcap::put_u8(f, opcode);
    mcap::put_u64(f, content.size());
    f.insert(f.end(), content.begin(), content.end());
  };
  std::vector<std::uint8_t> c;
  mcap::put_string(c, "");
  mcap::put_string(c, "teleop_log 0.1");
  record(mcap::kHeader, c);
  c.clear();
  mcap::put_u16(c, 1);
  mcap::put_string(c, std::string(LogType<msgs::Ping>::kSchemaName));
  mcap::put_string(c, "omgidl");
  mcap::put_string(c, "struct Ping {};");
  record(mcap::kSchema, c);
  c.clear();
  mcap::put_u16(c, 1);
  mcap::put_u16(c, 1);
  mcap::put_string(c, "link/ping");
  mcap::put_string(c, "cdr");
  mcap::put_u32(c, 0);  // no metadata
  record(mcap::kChannel, c);
  for (std::uint32_t i = 0; i < 2; ++i) {
    c.clear();
    mcap::put_u16(c, 1);
    mcap::put_u32(c, i + 1);
    mcap::put_u64(c, 100 + i);
    mcap::put_u64(c, 100 + i);
    std::uint8_t payload[256];
    const std::size_t n = cdr::encode(pings[i], payload, sizeof(payload));
    c.insert(c.end(), payload, payload + n);
    record(mcap::kMessage, c);
  }
  record(mcap::kDataEnd, {0, 0, 0, 0});  // CRC 0: not computed
  record(mcap::kFooter, std::vector<std::uint8_t>(20, 0));
  f.insert(f.end(), std::begin(mcap::kMagic), std::end(mcap::kMagic));
  const std::string path = dir.file("old.mcap");
  spit(path, std::vector<char>(f.begin(), f.end()), f.size());

  std::vector<msgs::Ping> read;
  Reader reader(path);
  reader.for_each<msgs::Ping>("link/ping", [&](const msgs::Ping& p, const MessageView&) {
    read.push_back(p);
  });
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0], pings[0]);
  EXPECT_EQ(read[1], pings[1]);
  EXPECT_TRUE(reader.summary().complete);
  EXPECT_EQ(reader.summary().chunk_count, 0u);

  const std::string fixed = dir.file("old.recovered.mcap");
  EXPECT_EQ(recover(path, fixed).messages, 2u);
  Reader again(fixed);
  EXPECT_EQ(again.summary().chunk_count, 1u);
  EXPECT_EQ(again.summary().compression, "none");
  EXPECT_TRUE(again.summary().statistics_match);
  EXPECT_EQ(again.summary().message_count, 2u);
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
