#pragma once
// MCAP container constants and the synchronous record builder shared by the Recorder's
// writer thread and by `teleop-log recover`. Written from the public MCAP specification
// (https://mcap.dev/spec): little endian; a record is opcode (uint8) + content length
// (uint64) + content; strings are uint32 length + bytes; maps are uint32 byte length +
// entries. Messages go into Chunk records (optionally compressed), each followed by one
// MessageIndex per channel it holds; Schema and Channel records stay outside chunks, so a
// file cut at any byte is a valid prefix of complete chunks plus at most one torn record.
// finish() writes the summary a viewer seeks with: schemas, channels, statistics and one
// ChunkIndex per chunk (time range, offset, where its message indexes are).

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "log/compression.hpp"

namespace teleop::log::mcap {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kRecordPrefix = 1 + 8;  // opcode + content length

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

using Metadata = std::map<std::string, std::string>;

// CRC-32 (IEEE 802.3, reflected, as zlib), incremental: crc = crc32_update(crc, ...), start 0.
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) noexcept;

// Builds a file in memory, record by record; the owner moves bytes out with pending() /
// consume_pending(). Messages collect in the open chunk, which is compressed and moved to
// pending() when it reaches `chunk_size` uncompressed bytes or the owner calls close_chunk().
// Keeps what the summary needs (schemas, channels, statistics, chunk indexes) and the running
// CRC of the data section.
class Writer {
 public:
  static constexpr std::size_t kDefaultChunkSize = 1 << 20;

  explicit Writer(Compression compression = Compression::kNone,
                  std::size_t chunk_size = kDefaultChunkSize);

  void start(std::string_view profile, std::string_view library);
  // A Metadata record (name + key/value map) in the data section, listed in the summary by a
  // MetadataIndex.
  void add_metadata(std::string_view name, const Metadata& metadata);
  void add_schema(std::uint16_t id, std::string_view name, std::string_view encoding,
                  std::string_view data);
  void add_channel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                   std::string_view message_encoding, const Metadata& metadata);
  // `sequence` of 0 means: number messages per channel, 1, 2, ...
  void add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  // Moves the open chunk (if it holds a message) and its message indexes to pending().
  void close_chunk();
  // DataEnd, summary (schemas, channels, statistics, chunk indexes), summary offsets, footer,
  // magic; closes the open chunk first.
  void finish();

  const std::vector<std::uint8_t>& pending() const noexcept { return pending_; }
  void consume_pending() noexcept;
  std::uint64_t bytes_produced() const noexcept { return consumed_ + pending_.size(); }
  std::uint64_t message_count() const noexcept { return message_count_; }
  // Messages in the open chunk (not in pending() yet).
  std::uint64_t open_chunk_messages() const noexcept { return chunk_messages_; }
  bool finished() const noexcept { return finished_; }

 private:
  struct SchemaRecord {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRecord {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    Metadata metadata;
    std::uint64_t message_count = 0;
    std::uint32_t next_sequence = 1;
    // The open chunk's message index: (log time, offset in the uncompressed records).
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;
  };
  struct MetadataIndexRecord {
    std::uint64_t offset, length;
    std::string name;
  };
  struct ChunkIndexRecord {
    std::uint64_t start_time, end_time, offset, length;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
    std::uint64_t message_index_length, compressed_size, uncompressed_size;
  };

  void hash_data_section() noexcept;
  ChannelRecord* find_channel(std::uint16_t id) noexcept;
  void write_message_indexes(ChunkIndexRecord& chunk);
  void write_summary_records();
  void write_summary_schemas();
  void write_summary_channels();
  void write_statistics();
  void write_chunk_indexes();
  void write_metadata_indexes();

  std::vector<std::uint8_t> pending_;
  std::uint64_t consumed_ = 0;
  std::size_t hashed_ = 0;  // bytes of pending_ already in data_crc_
  std::uint32_t data_crc_ = 0;
  bool finished_ = false;
  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;

  Compressor compressor_;
  std::size_t chunk_size_;
  std::vector<std::uint8_t> chunk_;  // the open chunk's records, uncompressed
  std::uint64_t chunk_messages_ = 0;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndexRecord> chunk_indexes_;
  std::vector<MetadataIndexRecord> metadata_indexes_;
};

// Little-endian appenders used by the writer (and tests that forge records).
void put_u8(std::vector<std::uint8_t>& out, std::uint8_t v);
void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v);
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v);
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v);
void put_string(std::vector<std::uint8_t>& out, std::string_view s);

}  // namespace teleop::log::mcap
