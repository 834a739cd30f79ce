#pragma once
// Reads MCAP files written by the Recorder (and other MCAP files, chunked -- uncompressed,
// zstd or lz4 -- or not) without trusting them: every length is checked against the record
// and the file, no allocation follows a length larger than the bytes that exist or the
// 256 MiB record limit, and each chunk is checked against its CRC. Three outcomes:
//   * a complete file (footer + trailing magic, summary checked against its CRC);
//   * a torn tail (crash while recording): the records before it are delivered and
//     summary().torn_tail / valid_end tell where the valid data ends;
//   * garbage: std::runtime_error "<file>: <what> at byte offset N".
// Records are streamed in file order, a chunk's records when the pass reaches the chunk; the
// message indexes and the summary's chunk indexes are for seeking readers and not used here.
// Channels are presented with today's names (log/format.hpp): a log of an older format
// version reads as if it had been recorded now.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "log/cdr.hpp"
#include "log/mcap_format.hpp"

namespace teleop::log {

namespace detail {
class Cursor;
}

struct SchemaInfo {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};

struct ChannelInfo {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0 = no schema
  std::string topic, message_encoding;  // topic: today's name (log/format.hpp)
  std::string recorded_topic;           // the name the file holds
  mcap::Metadata metadata;
  std::string schema_name;  // today's name of the schema the channel holds; "" when schema_id is 0
  std::uint64_t message_count = 0;
};

struct FileSummary {
  std::string profile, library;  // from the Header record
  int format_version = 1;        // log/format.hpp; 1 when the file does not say
  std::map<std::string, mcap::Metadata> metadata;  // the Metadata records, by name
  std::vector<SchemaInfo> schemas;    // in file order
  std::vector<ChannelInfo> channels;  // in file order, with message counts
  std::uint64_t message_count = 0;
  std::uint64_t start_time_ns = 0, end_time_ns = 0;  // log time range (0, 0 if no message)
  std::uint64_t file_size = 0;
  bool complete = false;     // footer and trailing magic present
  bool has_summary = false;  // a summary section was present and well formed
  bool torn_tail = false;    // the file does not end with footer + magic
  std::uint64_t valid_end = 0;  // end of the last complete record (== file_size if complete)
  std::uint64_t chunk_count = 0;  // complete chunks read
  std::string compression;        // of the first chunk: "none", "zstd", "lz4"; "" if no chunk
  bool statistics_present = false;
  bool statistics_match = false;  // summary statistics (messages, chunks) equal what was read
};

struct MessageView {
  const ChannelInfo& channel;
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  const std::uint8_t* data;  // valid during the callback only
  std::size_t size;
  std::uint64_t offset;  // file offset of the Message record, or of the Chunk holding it
  const std::string& file;

  // Decodes the payload as T, also a record of T's older layout (log::AppendedFields); throws
  // std::runtime_error "<file>: ..." if the channel's schema is not T's or the payload is
  // malformed.
  template <class T>
  T decode() const {
    if (channel.schema_name != LogType<T>::kSchemaName || channel.message_encoding != "cdr") {
      throw std::runtime_error(file + ": channel '" + channel.topic + "' holds '" +
                               channel.schema_name + "' (" + channel.message_encoding +
                               "), not '" + std::string(LogType<T>::kSchemaName) +
                               "' at byte offset " + std::to_string(offset));
    }
    T out{};
    std::string error;
    if (!cdr::decode(data, size, out, error, cdr::OlderLayouts::kAccept)) {
      throw std::runtime_error(file + ": bad CDR payload in message on '" + channel.topic +
                               "': " + error + ", record at byte offset " +
                               std::to_string(offset));
    }
    return out;
  }
};

class Reader {
 public:
  // Opens the file and checks the leading magic and the Header record; throws on failure.
  explicit Reader(std::string path);
  // Reads an MCAP image held in memory (a file mapped or received by other means, a fuzzer's
  // input): same checks and outcomes as a file; `name` stands for the path in messages. The
  // bytes are not copied and must outlive the Reader.
  Reader(const std::uint8_t* data, std::size_t size, std::string name);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  using MessageCallback = std::function<void(const MessageView&)>;

  // One pass over the file: every message in file order. Throws on garbage.
  void for_each_message(const MessageCallback& callback);

  // Every message of the channel `topic`, decoded as T. Throws if there is no such channel
  // or it does not hold T. Returns the number of messages delivered.
  template <class T>
  std::size_t for_each(std::string_view topic,
                       const std::function<void(const T&, const MessageView&)>& callback) {
    std::size_t n = 0;
    for_each_message([&](const MessageView& m) {
      if (m.channel.topic != topic) return;
      callback(m.template decode<T>(), m);
      ++n;
    });
    require_channel(topic);
    return n;
  }

  // The file's channels, counts and state; runs a pass if none has run yet.
  const FileSummary& summary();

  const std::string& path() const noexcept { return path_; }

 private:
  struct Pass;
  struct Scan;
  void reset_summary();
  bool read_record(std::uint64_t offset, std::uint8_t* prefix, std::uint64_t& length);
  void on_footer(Scan& scan, const std::uint8_t* prefix, detail::Cursor& c, std::uint64_t offset,
                 std::uint64_t next);
  void on_summary_record(Scan& scan, const std::uint8_t* prefix, detail::Cursor& c,
                         std::uint64_t offset);
  void read_statistics(Scan& scan, detail::Cursor& c, std::uint64_t offset);
  void check_statistics(const Scan& scan);
  void on_data_record(Pass& pass, std::uint8_t opcode, detail::Cursor& c, std::uint64_t offset);
  void on_schema(Pass& pass, detail::Cursor& c, std::uint64_t offset);
  void on_channel(Pass& pass, detail::Cursor& c, std::uint64_t offset);
  void on_metadata(detail::Cursor& c, std::uint64_t offset);
  void on_message(Pass& pass, detail::Cursor& c, std::uint64_t offset, std::uint64_t view_offset);
  void on_chunk(Pass& pass, detail::Cursor& c, std::uint64_t offset);
  void chunk_records(Pass& pass, std::uint64_t start_time, std::uint64_t end_time,
                     std::uint64_t chunk_offset);
  void require_channel(std::string_view topic) const;
  [[noreturn]] void garbage(const std::string& what, std::uint64_t offset) const;
  bool read_at(std::uint64_t offset, void* out, std::size_t size);
  bool zeros_from(std::uint64_t offset);
  void parse_summary(std::uint64_t offset);
  void read_header();  // after the source (file or memory) is set up; throws on failure

  std::string path_;
  std::FILE* file_ = nullptr;
  static constexpr std::uint64_t kUnknownPos = ~std::uint64_t{0};
  std::uint64_t file_pos_ = kUnknownPos;  // where file_ stands, if known (skips the seek)
  const std::uint8_t* memory_ = nullptr;  // set instead of file_ for an in-memory image
  FileSummary summary_;
  bool scanned_ = false;
  std::uint64_t data_start_ = 0;  // first record after the Header
  std::vector<std::uint8_t> buffer_;
};

// Rewrites a (possibly torn) recording into a complete, indexed file: every message of every
// complete chunk (or unchunked record) kept, in chunks compressed as the input's first chunk
// (uncompressed for an unchunked input), then the summary, chunk indexes and footer. Throws std::runtime_error on garbage or I/O errors.
struct RecoverResult {
  std::uint64_t messages = 0;
  bool was_torn = false;
  std::uint64_t valid_end = 0;
};
RecoverResult recover(const std::string& input, const std::string& output);

}  // namespace teleop::log
