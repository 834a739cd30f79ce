// Fuzz target: the MCAP log reader (log/reader.hpp) on arbitrary bytes, through its
// from-memory entry point: open, one pass over every message (decoding each one whose
// channel names a recordable type), then the summary.
//
// Oracles besides the sanitizers (reader.hpp's contract):
//   * garbage is a std::runtime_error "<name>: <what> at byte offset N", nothing else;
//   * a file that reads without error has a consistent summary: valid_end <= file_size,
//     complete == !torn_tail, complete implies valid_end == file_size, per-channel message
//     counts add up to the total and match what the callback saw;
//   * MessageView::decode<T> either returns or throws the documented runtime_error.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "log/reader.hpp"

namespace teleop::fuzz {
namespace {

const std::string kName = "fuzz.mcap";

void expect_documented(const std::runtime_error& e, const char* where) {
  const std::string what = e.what();
  if (!starts_with(what, kName + ": ")) finding("%s: error without the file name: '%s'", where, what.c_str());
}

void read_all(const std::uint8_t* data, std::size_t size) {
  log::Reader reader(data, size, kName);
  std::uint64_t seen = 0;
  reader.for_each_message([&](const log::MessageView& m) {
    ++seen;
    if (m.offset >= size) finding("message record offset %llu beyond the %zu-byte file",
                                  static_cast<unsigned long long>(m.offset), size);
    // Decode as the channel's type when it is one of ours (and as a wrong type once, which
    // must be refused with the documented message).
    bool matched = false;
    log::for_each_log_type([&](auto sample) {
      using T = decltype(sample);
      if (m.channel.schema_name != log::LogType<T>::kSchemaName) return;
      matched = true;
      try {
        (void)m.template decode<T>();
      } catch (const std::runtime_error& e) {
        expect_documented(e, "decode");
      }
    });
    if (!matched) {
      try {
        (void)m.template decode<msgs::Ping>();
        if (m.channel.schema_name != log::LogType<msgs::Ping>::kSchemaName)
          finding("decode<Ping> accepted a channel of schema '%s'", m.channel.schema_name.c_str());
      } catch (const std::runtime_error& e) {
        expect_documented(e, "decode");
      }
    }
  });
  const log::FileSummary& s = reader.summary();
  if (s.file_size != size) finding("file_size %llu, input %zu", static_cast<unsigned long long>(s.file_size), size);
  if (s.valid_end > s.file_size) finding("valid_end beyond the end of the file");
  if (s.complete == s.torn_tail) finding("complete and torn_tail agree (%d)", s.complete);
  if (s.complete && s.valid_end != s.file_size) finding("complete file with valid_end != file_size");
  if (s.message_count != seen) finding("summary counts %llu messages, the callback saw %llu",
                                       static_cast<unsigned long long>(s.message_count),
                                       static_cast<unsigned long long>(seen));
  std::uint64_t per_channel = 0;
  for (const auto& c : s.channels) per_channel += c.message_count;
  if (per_channel != s.message_count) finding("channel message counts do not add up");
  if (s.message_count > 0 && s.start_time_ns > s.end_time_ns) finding("start_time after end_time");
}

}  // namespace
}  // namespace teleop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleop;
  try {
    fuzz::read_all(data, size);
  } catch (const std::runtime_error& e) {
    fuzz::expect_documented(e, "reader");
  } catch (const std::exception& e) {
    fuzz::finding("the reader threw %s, not runtime_error: '%s'", typeid(e).name(), e.what());
  } catch (...) {
    fuzz::finding("the reader threw a non-std exception");
  }
  return 0;
}
