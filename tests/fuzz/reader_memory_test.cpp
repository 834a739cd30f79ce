// The MCAP reader's from-memory entry point (the one fuzz_mcap_reader drives) must behave
// exactly like reading the same bytes from a file: same summary, same messages, same error
// (with the given name in place of the path) for every truncation of a real recording.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "log/reader.hpp"
#include "log/recorder.hpp"

namespace teleop::log {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

class ReaderMemory : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "teleop_fuzz_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    const std::string path = (dir_ / "rec.mcap").string();
    auto rec = Recorder::open(path);
    const auto ref = rec->add_channel<msgs::Reference>("teleop/v1/reference");
    const auto fb = rec->add_channel<msgs::Feedback>("teleop/v1/feedback");
    for (std::uint64_t i = 1; i <= 5; ++i) {
      msgs::Reference r;
      r.header.sequence_number = i;
      r.p_WSref = {0.1 * static_cast<double>(i), 0, 1};
      msgs::Feedback f;
      f.header.sequence_number = i;
      f.in_contact = i % 2 == 0;
      ASSERT_TRUE(rec->record(ref, r, static_cast<std::int64_t>(i) * 1000, 0));
      ASSERT_TRUE(rec->record(fb, f, static_cast<std::int64_t>(i) * 1000 + 1, 0));
    }
    ASSERT_TRUE(rec->close());
    std::ifstream in(path, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes_.size(), 100u);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Everything observable from one pass: messages (channel, sequence, payload), summary, or
  // the error text with the source name replaced.
  static std::string observe(Reader& reader, const std::string& name) {
    std::string out;
    try {
      reader.for_each_message([&](const MessageView& m) {
        out += m.channel.topic + "#" + std::to_string(m.sequence) + "@" + std::to_string(m.offset) +
               ":" + std::string(reinterpret_cast<const char*>(m.data), m.size) + "|";
      });
      const FileSummary& s = reader.summary();
      out += "n=" + std::to_string(s.message_count) + " complete=" + std::to_string(s.complete) +
             " torn=" + std::to_string(s.torn_tail) + " end=" + std::to_string(s.valid_end) +
             " stats=" + std::to_string(s.statistics_match) + " channels=" + std::to_string(s.channels.size());
    } catch (const std::runtime_error& e) {
      std::string what = e.what();
      EXPECT_EQ(what.rfind(name + ": ", 0), 0u) << what;
      out += "error:" + what.substr(name.size());
    }
    return out;
  }

  std::string via_file(std::size_t prefix) {
    const std::string path = (dir_ / "cut.mcap").string();
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(prefix));
    }
    try {
      Reader reader(path);
      return observe(reader, path);
    } catch (const std::runtime_error& e) {
      return std::string("open:") + std::string(e.what()).substr(path.size());
    }
  }
  std::string via_memory(std::size_t prefix) {
    const std::string name = "memory.mcap";
    try {
      Reader reader(bytes_.data(), prefix, name);
      return observe(reader, name);
    } catch (const std::runtime_error& e) {
      return std::string("open:") + std::string(e.what()).substr(name.size());
    }
  }

  fs::path dir_;
  Bytes bytes_;
};

TEST_F(ReaderMemory, CompleteRecordingReadsLikeTheFile) {
  const std::string memory = via_memory(bytes_.size());
  EXPECT_EQ(memory, via_file(bytes_.size()));
  EXPECT_NE(memory.find("n=10 complete=1 torn=0"), std::string::npos) << memory;

  Reader reader(bytes_.data(), bytes_.size(), "memory.mcap");
  std::size_t n = 0;
  reader.for_each<msgs::Reference>("teleop/v1/reference", [&](const msgs::Reference& r, const MessageView&) {
    ++n;
    EXPECT_EQ(r.header.sequence_number, n);
    EXPECT_DOUBLE_EQ(r.p_WSref[0], 0.1 * static_cast<double>(n));
  });
  EXPECT_EQ(n, 5u);
}

TEST_F(ReaderMemory, EveryTruncationReadsLikeTheFile) {
  // Steps of 11 bytes keep this quick while still landing inside every record kind.
  for (std::size_t prefix = 0; prefix < bytes_.size(); prefix += 11) {
    ASSERT_EQ(via_memory(prefix), via_file(prefix)) << "prefix of " << prefix << " bytes";
  }
}

TEST_F(ReaderMemory, EmptyAndForeignInputsAreNamedErrors) {
  try {
    Reader reader(nullptr, 0, "empty.mcap");
    FAIL() << "an empty image was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "empty.mcap: file too short for the MCAP magic (0 bytes) at byte offset 0");
  }
  const std::string text = "not an mcap file at all";
  try {
    Reader reader(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), "text.mcap");
    FAIL() << "text was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "text.mcap: not an MCAP file (bad magic) at byte offset 0");
  }
}

}  // namespace
}  // namespace teleop::log
