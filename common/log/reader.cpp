#include "log/reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "log/compression.hpp"
#include "log/format.hpp"

namespace teleop::log {

namespace detail {

// We never write records this large; a bigger length is corruption, not data, and is refused
// before anything is allocated for it.
constexpr std::uint64_t kMaxRecordLength = std::uint64_t{256} << 20;

struct FormatError {
  std::string what;
  std::uint64_t offset;
};

// Bounded little-endian parser over one record's content.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size, std::uint64_t file_offset)
      : data_(data), size_(size), base_(file_offset) {}

  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(uint(1, what)); }
  std::uint16_t u16(const char* what) { return static_cast<std::uint16_t>(uint(2, what)); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(uint(4, what)); }
  std::uint64_t u64(const char* what) { return uint(8, what); }
  std::string string(const char* what) {
    const std::uint32_t n = u32(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  mcap::Metadata metadata(const char* what) {
    const std::uint32_t n = u32(what);
    need(n, what);
    Cursor inner(data_ + pos_, n, base_ + pos_);
    pos_ += n;
    mcap::Metadata out;
    while (inner.remaining() > 0) {
      std::string key = inner.string("metadata key");
      out[key] = inner.string("metadata value");
    }
    return out;
  }
  std::size_t remaining() const { return size_ - pos_; }
  std::size_t position() const { return pos_; }
  const std::uint8_t* here() const { return data_ + pos_; }
  std::uint64_t file_offset() const { return base_ + pos_; }

 private:
  void need(std::uint64_t n, const char* what) {
    if (n > remaining()) {
      throw FormatError{std::string(what) + " needs " + std::to_string(n) + " bytes but the record has " +
                            std::to_string(remaining()) + " left",
                        file_offset()};
    }
  }
  std::uint64_t uint(std::size_t n, const char* what) {
    need(n, what);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{data_[pos_ + i]} << (8 * i);
    pos_ += n;
    return v;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

}  // namespace detail

namespace {

using detail::Cursor;
using detail::FormatError;
using detail::kMaxRecordLength;

std::string hex2(unsigned v) {
  char s[8];
  std::snprintf(s, sizeof(s), "0x%02x", v & 0xFFu);
  return s;
}

}  // namespace

Reader::Reader(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) {
    const int err = errno;
    throw std::runtime_error(path_ + ": cannot open: " + std::strerror(err));
  }
  // A pass reads the records in file order: a large stdio buffer and no seek between
  // consecutive reads (read_at) make that a few big reads instead of two syscalls a record.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  if (fseeko(file_, 0, SEEK_END) != 0) {
    std::fclose(file_);
    throw std::runtime_error(path_ + ": cannot seek: " + std::strerror(errno));
  }
  summary_.file_size = static_cast<std::uint64_t>(ftello(file_));
  read_header();
}

Reader::Reader(const std::uint8_t* data, std::size_t size, std::string name)
    : path_(std::move(name)), memory_(data) {
  summary_.file_size = size;
  read_header();
}

void Reader::read_header() {
  // Closing here (not only in the destructor) because a throwing constructor runs none.
  auto close_source = [this] {
    if (file_) std::fclose(file_);
    file_ = nullptr;
  };
  std::uint8_t magic[8];
  if (summary_.file_size < sizeof(magic) || !read_at(0, magic, sizeof(magic))) {
    close_source();
    throw std::runtime_error(path_ + ": file too short for the MCAP magic (" +
                             std::to_string(summary_.file_size) + " bytes) at byte offset 0");
  }
  if (std::memcmp(magic, mcap::kMagic, sizeof(magic)) != 0) {
    close_source();
    throw std::runtime_error(path_ + ": not an MCAP file (bad magic) at byte offset 0");
  }
  data_start_ = sizeof(magic);
  std::uint8_t prefix[mcap::kRecordPrefix];
  if (summary_.file_size - data_start_ < sizeof(prefix)) return;  // torn inside the header
  read_at(data_start_, prefix, sizeof(prefix));
  std::uint64_t length = 0;
  for (int i = 0; i < 8; ++i) length |= std::uint64_t{prefix[1 + i]} << (8 * i);
  try {
    if (prefix[0] != mcap::kHeader) {
      throw FormatError{"first record is opcode " + hex2(prefix[0]) + ", not Header", data_start_};
    }
    if (length > summary_.file_size - data_start_ - sizeof(prefix)) return;  // torn header
    if (length > kMaxRecordLength) throw FormatError{"Header record too long", data_start_};
    buffer_.resize(length);
    read_at(data_start_ + sizeof(prefix), buffer_.data(), length);
    Cursor c(buffer_.data(), length, data_start_ + sizeof(prefix));
    summary_.profile = c.string("header profile");
    summary_.library = c.string("header library");
    data_start_ += sizeof(prefix) + length;
  } catch (const FormatError& e) {
    close_source();
    throw std::runtime_error(path_ + ": " + e.what + " at byte offset " + std::to_string(e.offset));
  }
}

Reader::~Reader() {
  if (file_) std::fclose(file_);
}

void Reader::garbage(const std::string& what, std::uint64_t offset) const {
  throw std::runtime_error(path_ + ": " + what + " at byte offset " + std::to_string(offset));
}

bool Reader::read_at(std::uint64_t offset, void* out, std::size_t size) {
  if (memory_ || !file_) {
    if (!memory_ || offset > summary_.file_size || size > summary_.file_size - offset) return false;
    if (size > 0) std::memcpy(out, memory_ + offset, size);
    return true;
  }
  if (offset != file_pos_) {
    file_pos_ = kUnknownPos;
    if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) return false;
    file_pos_ = offset;
  }
  const std::size_t got = std::fread(out, 1, size, file_);
  file_pos_ = got == size ? file_pos_ + size : kUnknownPos;
  return got == size;
}

bool Reader::zeros_from(std::uint64_t offset) {
  std::uint8_t block[65536];
  while (offset < summary_.file_size) {
    const auto n = static_cast<std::size_t>(
        std::min<std::uint64_t>(sizeof(block), summary_.file_size - offset));
    if (!read_at(offset, block, n)) return false;
    if (std::any_of(block, block + n, [](std::uint8_t b) { return b != 0; })) return false;
    offset += n;
  }
  return true;
}

void Reader::require_channel(std::string_view topic) const {
  for (const auto& c : summary_.channels) {
    if (c.topic == topic) return;
  }
  throw std::runtime_error(path_ + ": no channel '" + std::string(topic) + "'");
}

const FileSummary& Reader::summary() {
  if (!scanned_) for_each_message([](const MessageView&) {});
  return summary_;
}

// What one pass has seen so far of the data section's definitions.
struct Reader::Pass {
  const MessageCallback& callback;
  std::map<std::uint16_t, std::size_t> channel_index, schema_index;  // id -> summary_ index
  std::vector<std::uint8_t> records;  // the current chunk, decompressed
};

void Reader::on_schema(Pass& pass, Cursor& c, std::uint64_t offset) {
  SchemaInfo schema;
  schema.id = c.u16("schema id");
  schema.name = c.string("schema name");
  schema.encoding = c.string("schema encoding");
  schema.data = c.string("schema data");
  if (schema.id == 0) throw FormatError{"schema id 0 is reserved", offset};
  auto it = pass.schema_index.find(schema.id);
  if (it == pass.schema_index.end()) {
    pass.schema_index[schema.id] = summary_.schemas.size();
    summary_.schemas.push_back(std::move(schema));
  } else if (summary_.schemas[it->second].name != schema.name) {
    throw FormatError{"schema " + std::to_string(schema.id) + " redefined", offset};
  }
}

void Reader::on_channel(Pass& pass, Cursor& c, std::uint64_t offset) {
  ChannelInfo channel;
  channel.id = c.u16("channel id");
  channel.schema_id = c.u16("channel schema_id");
  channel.topic = c.string("channel topic");
  channel.message_encoding = c.string("channel message_encoding");
  channel.metadata = c.metadata("channel metadata");
  if (channel.schema_id != 0) {
    auto sit = pass.schema_index.find(channel.schema_id);
    if (sit == pass.schema_index.end()) {
      throw FormatError{"channel " + std::to_string(channel.id) + " refers to unknown schema " +
                            std::to_string(channel.schema_id),
                        offset};
    }
    channel.schema_name = summary_.schemas[sit->second].name;
  }
  channel.recorded_topic = channel.topic;
  format::to_current(summary_.format_version, channel.topic, channel.schema_name);
  auto it = pass.channel_index.find(channel.id);
  if (it == pass.channel_index.end()) {
    pass.channel_index[channel.id] = summary_.channels.size();
    summary_.channels.push_back(std::move(channel));
  } else if (summary_.channels[it->second].topic != channel.topic ||
             summary_.channels[it->second].schema_id != channel.schema_id) {
    throw FormatError{"channel " + std::to_string(channel.id) + " redefined", offset};
  }
}

// A Metadata record; "teleop_log" carries the format version (log/format.hpp).
void Reader::on_metadata(Cursor& c, std::uint64_t offset) {
  std::string name = c.string("metadata name");
  mcap::Metadata metadata = c.metadata("metadata map");
  if (name == format::kMetadataName) {
    const auto it = metadata.find(std::string(format::kVersionKey));
    const std::string value = it == metadata.end() ? "" : it->second;
    char* end = nullptr;
    const long version = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || version < 1 || version > 1000000) {
      throw FormatError{"metadata '" + name + "': '" + std::string(format::kVersionKey) + "' = '" +
                            value + "' is not a format version (an integer >= 1)",
                        offset};
    }
    if (!summary_.channels.empty()) {
      throw FormatError{"metadata '" + name + "' after the first channel", offset};
    }
    summary_.format_version = static_cast<int>(version);
  }
  summary_.metadata[std::move(name)] = std::move(metadata);
}

// `offset` names the record in errors; `view_offset` is the file offset the view reports
// (the record's, or its chunk's).
void Reader::on_message(Pass& pass, Cursor& c, std::uint64_t offset, std::uint64_t view_offset) {
  FileSummary& s = summary_;
  const std::uint16_t channel_id = c.u16("message channel_id");
  const std::uint32_t sequence = c.u32("message sequence");
  const std::uint64_t log_time = c.u64("message log_time");
  const std::uint64_t publish_time = c.u64("message publish_time");
  auto it = pass.channel_index.find(channel_id);
  if (it == pass.channel_index.end()) {
    throw FormatError{"message on unknown channel " + std::to_string(channel_id), offset};
  }
  ChannelInfo& channel = s.channels[it->second];
  if (s.message_count == 0 || log_time < s.start_time_ns) s.start_time_ns = log_time;
  if (s.message_count == 0 || log_time > s.end_time_ns) s.end_time_ns = log_time;
  ++s.message_count;
  ++channel.message_count;
  const MessageView view{channel,  sequence,      log_time,    publish_time,
                         c.here(), c.remaining(), view_offset, path_};
  pass.callback(view);
}

// A Chunk: its header checked against what it holds, the records decompressed, their CRC
// checked, then each inner record handled as in the data section. Errors inside name the
// chunk's file offset and the offset within its uncompressed records.
void Reader::on_chunk(Pass& pass, Cursor& c, std::uint64_t offset) {
  const std::uint64_t start_time = c.u64("chunk message_start_time");
  const std::uint64_t end_time = c.u64("chunk message_end_time");
  const std::uint64_t size = c.u64("chunk uncompressed_size");
  const std::uint32_t crc = c.u32("chunk uncompressed_crc");
  const std::string name = c.string("chunk compression");
  const std::uint64_t compressed = c.u64("chunk records length");
  mcap::Compression compression{};
  if (name == "none" || !mcap::parse_compression(name, compression)) {
    throw FormatError{"chunk compression '" + name + "' is not supported (\"\", zstd, lz4)", offset};
  }
  if (compressed != c.remaining()) {
    throw FormatError{"chunk records length " + std::to_string(compressed) + " but the record holds " +
                          std::to_string(c.remaining()) + " bytes",
                      offset};
  }
  if (size > kMaxRecordLength) {
    throw FormatError{"chunk uncompressed_size " + std::to_string(size) +
                          " exceeds the 256 MiB limit",
                      offset};
  }
  const std::string error = mcap::decompress(compression, c.here(), c.remaining(),
                                             static_cast<std::size_t>(size), pass.records);
  if (!error.empty()) throw FormatError{"chunk: " + error, offset};
  if (crc != 0 && mcap::crc32_update(0, pass.records.data(), pass.records.size()) != crc) {
    throw FormatError{"chunk CRC mismatch (uncompressed records)", offset};
  }
  try {
    chunk_records(pass, start_time, end_time, offset);
  } catch (const FormatError& e) {
    throw FormatError{"in the chunk: " + e.what + " at offset " + std::to_string(e.offset) +
                          " of its uncompressed records",
                      offset};
  }
  ++summary_.chunk_count;
  if (summary_.compression.empty()) summary_.compression = name.empty() ? "none" : name;
}

// The records of the decompressed chunk; FormatError offsets are within the records.
void Reader::chunk_records(Pass& pass, std::uint64_t start_time, std::uint64_t end_time,
                           std::uint64_t chunk_offset) {
  const std::uint8_t* data = pass.records.data();
  const std::uint64_t size = pass.records.size();
  for (std::uint64_t pos = 0; pos < size;) {
    Cursor prefix(data + pos, static_cast<std::size_t>(size - pos), pos);
    const std::uint8_t opcode = prefix.u8("record opcode");
    const std::uint64_t length = prefix.u64("record length");
    if (length > prefix.remaining()) {
      throw FormatError{"record length " + std::to_string(length) + " runs past the chunk", pos};
    }
    Cursor c(prefix.here(), static_cast<std::size_t>(length), pos + mcap::kRecordPrefix);
    if (opcode == mcap::kSchema) {
      on_schema(pass, c, pos);
    } else if (opcode == mcap::kChannel) {
      on_channel(pass, c, pos);
    } else if (opcode == mcap::kMessage) {
      Cursor times(c.here(), c.remaining(), c.file_offset());
      times.u16("message channel_id");
      times.u32("message sequence");
      const std::uint64_t log_time = times.u64("message log_time");
      if (log_time < start_time || log_time > end_time) {
        throw FormatError{"message log_time " + std::to_string(log_time) +
                              " outside the chunk's range [" + std::to_string(start_time) + ", " +
                              std::to_string(end_time) + "]",
                          pos};
      }
      on_message(pass, c, pos, chunk_offset);
    } else if (opcode <= mcap::kDataEnd) {
      throw FormatError{"record opcode " + hex2(opcode) + " not allowed in a chunk", pos};
    }
    pos += mcap::kRecordPrefix + length;
  }
}

void Reader::on_data_record(Pass& pass, std::uint8_t opcode, Cursor& c, std::uint64_t offset) {
  switch (opcode) {
    case mcap::kHeader:
      throw FormatError{"second Header record", offset};
    case mcap::kSchema:
      on_schema(pass, c, offset);
      break;
    case mcap::kChannel:
      on_channel(pass, c, offset);
      break;
    case mcap::kMessage:
      on_message(pass, c, offset, offset);
      break;
    case mcap::kChunk:
      on_chunk(pass, c, offset);
      break;
    case mcap::kMetadata:
      on_metadata(c, offset);
      break;
    default:
      break;  // MessageIndex, Attachment, unknown: skipped, as the spec asks
  }
}

// What one pass keeps between records: the section it is in, the running CRCs and what the
// summary's Statistics record claims (checked against the pass at the end).
struct Reader::Scan {
  enum class Section { kData, kSummary } section = Section::kData;
  std::uint32_t data_crc = 0;
  std::uint64_t summary_begin = 0;
  std::uint32_t summary_crc = 0;
  bool stats_seen = false;
  std::uint64_t stats_count = 0, stats_chunks = 0;
  std::map<std::uint16_t, std::uint64_t> stats_channels;
};

void Reader::reset_summary() {
  FileSummary& s = summary_;
  s.schemas.clear();
  s.channels.clear();
  s.format_version = 1;
  s.metadata.clear();
  s.message_count = 0;
  s.start_time_ns = s.end_time_ns = 0;
  s.complete = s.has_summary = s.torn_tail = false;
  s.statistics_present = s.statistics_match = false;
  s.chunk_count = 0;
  s.compression.clear();
}

// Reads the record at `offset` (prefix, then its body into buffer_). False where the file
// ends inside it (torn, or simply unfinished); throws on a record that cannot be valid.
bool Reader::read_record(std::uint64_t offset, std::uint8_t* prefix, std::uint64_t& length) {
  const std::uint64_t remaining = summary_.file_size - offset;
  if (remaining < mcap::kRecordPrefix) return false;
  read_at(offset, prefix, mcap::kRecordPrefix);
  const std::uint8_t opcode = prefix[0];
  length = 0;
  for (int i = 0; i < 8; ++i) length |= std::uint64_t{prefix[1 + i]} << (8 * i);
  // A crash after the file grew but before its pages were written leaves zeros.
  if (opcode == 0 && zeros_from(offset)) return false;
  if (length > remaining - mcap::kRecordPrefix) return false;  // torn record
  if (opcode == 0) throw FormatError{"invalid opcode 0x00", offset};
  if (length > kMaxRecordLength) {
    throw FormatError{"record length " + std::to_string(length) + " exceeds the 256 MiB limit",
                      offset};
  }
  buffer_.resize(static_cast<std::size_t>(length));
  if (!read_at(offset + mcap::kRecordPrefix, buffer_.data(), buffer_.size())) {
    throw FormatError{"read error", offset};
  }
  return true;
}

// The Footer (record at `offset`, `next` just after it): checks the summary it points to and
// the trailing magic; the file is complete when both hold and nothing follows.
void Reader::on_footer(Scan& scan, const std::uint8_t* prefix, Cursor& c, std::uint64_t offset,
                       std::uint64_t next) {
  FileSummary& s = summary_;
  if (buffer_.size() != 20) throw FormatError{"Footer length " + std::to_string(buffer_.size()) + " is not 20", offset};
  const std::uint64_t summary_start = c.u64("footer summary_start");
  c.u64("footer summary_offset_start");
  const std::uint32_t crc = c.u32("footer summary_crc");
  if (scan.section == Scan::Section::kSummary) {
    if (summary_start != 0 && summary_start != scan.summary_begin) {
      throw FormatError{"footer summary_start " + std::to_string(summary_start) +
                            " is not where the summary begins (" +
                            std::to_string(scan.summary_begin) + ")",
                        offset};
    }
    scan.summary_crc = mcap::crc32_update(scan.summary_crc, prefix, mcap::kRecordPrefix);
    scan.summary_crc = mcap::crc32_update(scan.summary_crc, buffer_.data(), 16);
    if (summary_start != 0 && crc != 0 && crc != scan.summary_crc) {
      throw FormatError{"summary CRC mismatch", offset};
    }
    s.has_summary = summary_start != 0;
  }
  std::uint8_t magic[8];
  if (s.file_size - next < sizeof(magic)) return;  // torn inside the trailing magic
  read_at(next, magic, sizeof(magic));
  if (std::memcmp(magic, mcap::kMagic, sizeof(magic)) != 0) {
    throw FormatError{"bad trailing magic", next};
  }
  if (s.file_size != next + sizeof(magic)) {
    throw FormatError{std::to_string(s.file_size - next - sizeof(magic)) +
                          " bytes after the trailing magic",
                      next + sizeof(magic)};
  }
  s.complete = true;
  s.valid_end = s.file_size;
}

// A record of the summary section (after DataEnd): only the Statistics record is read; the
// others are indexes this reader does not need. Every byte goes into the summary CRC.
void Reader::on_summary_record(Scan& scan, const std::uint8_t* prefix, Cursor& c,
                               std::uint64_t offset) {
  const std::uint8_t opcode = prefix[0];
  switch (opcode) {
    case mcap::kStatistics:
      read_statistics(scan, c, offset);
      break;
    case mcap::kSchema:
    case mcap::kChannel:
    case mcap::kSummaryOffset:
    case mcap::kChunkIndex:
    case mcap::kAttachmentIndex:
    case mcap::kMetadataIndex:
      break;
    default:
      if (opcode <= mcap::kDataEnd) {
        throw FormatError{"record opcode " + hex2(opcode) + " not allowed in the summary", offset};
      }
      break;
  }
  scan.summary_crc = mcap::crc32_update(scan.summary_crc, prefix, mcap::kRecordPrefix);
  scan.summary_crc = mcap::crc32_update(scan.summary_crc, buffer_.data(), buffer_.size());
}

void Reader::read_statistics(Scan& scan, Cursor& c, std::uint64_t offset) {
  if (scan.stats_seen) throw FormatError{"duplicate Statistics record", offset};
  scan.stats_seen = true;
  scan.stats_count = c.u64("statistics message_count");
  c.u16("statistics schema_count");
  c.u32("statistics channel_count");
  c.u32("statistics attachment_count");
  c.u32("statistics metadata_count");
  scan.stats_chunks = c.u32("statistics chunk_count");
  c.u64("statistics message_start_time");
  c.u64("statistics message_end_time");
  const std::uint32_t n = c.u32("statistics channel_message_counts");
  if (n > c.remaining() || n % 10 != 0) {
    throw FormatError{"bad statistics channel_message_counts length", c.file_offset()};
  }
  for (std::uint32_t i = 0; i < n / 10; ++i) {
    const std::uint16_t id = c.u16("statistics channel id");
    scan.stats_channels[id] = c.u64("statistics channel count");
  }
}

// Whether the Statistics record (if any) matches what the pass counted.
void Reader::check_statistics(const Scan& scan) {
  FileSummary& s = summary_;
  if (!scan.stats_seen) return;
  s.statistics_present = true;
  bool match = scan.stats_count == s.message_count && scan.stats_chunks == s.chunk_count;
  for (const auto& ch : s.channels) {
    auto it = scan.stats_channels.find(ch.id);
    const std::uint64_t counted = it == scan.stats_channels.end() ? 0 : it->second;
    match = match && counted == ch.message_count;
  }
  s.statistics_match = match;
}

void Reader::for_each_message(const MessageCallback& callback) {
  FileSummary& s = summary_;
  reset_summary();
  Pass pass{callback, {}, {}, {}};
  Scan scan;
  // The data section CRC covers every byte before DataEnd, magic and header included.
  {
    std::vector<std::uint8_t> head(static_cast<std::size_t>(data_start_));
    read_at(0, head.data(), head.size());
    scan.data_crc = mcap::crc32_update(0, head.data(), head.size());
  }
  std::uint64_t offset = data_start_;
  s.valid_end = offset;
  try {
    std::uint8_t prefix[mcap::kRecordPrefix];
    std::uint64_t length = 0;
    while (read_record(offset, prefix, length)) {
      const std::uint8_t opcode = prefix[0];
      Cursor c(buffer_.data(), buffer_.size(), offset + sizeof(prefix));
      const std::uint64_t next = offset + sizeof(prefix) + length;
      if (opcode == mcap::kFooter) {
        on_footer(scan, prefix, c, offset, next);
        break;
      }
      if (scan.section == Scan::Section::kSummary) {
        on_summary_record(scan, prefix, c, offset);
      } else if (opcode == mcap::kDataEnd) {
        const std::uint32_t crc = c.u32("data_end data_section_crc");
        if (crc != 0 && crc != scan.data_crc) throw FormatError{"data section CRC mismatch", offset};
        scan.section = Scan::Section::kSummary;
        scan.summary_begin = next;
      } else {
        on_data_record(pass, opcode, c, offset);
        scan.data_crc = mcap::crc32_update(scan.data_crc, prefix, sizeof(prefix));
        scan.data_crc = mcap::crc32_update(scan.data_crc, buffer_.data(), buffer_.size());
      }
      offset = next;
      s.valid_end = offset;
    }
  } catch (const FormatError& e) {
    scanned_ = false;
    garbage(e.what, e.offset);
  }
  s.torn_tail = !s.complete;
  check_statistics(scan);
  scanned_ = true;
}

RecoverResult recover(const std::string& input, const std::string& output) {
  Reader reader(input);
  const FileSummary summary = reader.summary();
  std::FILE* out = std::fopen(output.c_str(), "wb");
  if (!out) {
    const int err = errno;
    throw std::runtime_error(output + ": cannot open for writing: " + std::strerror(err));
  }
  auto write_out = [&](mcap::Writer& w) {
    const auto& bytes = w.pending();
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), out) != bytes.size()) {
      const int err = errno;
      std::fclose(out);
      throw std::runtime_error(output + ": write failed: " + std::strerror(err));
    }
    w.consume_pending();
  };
  mcap::Compression compression = mcap::Compression::kNone;
  mcap::parse_compression(summary.compression, compression);  // "" or "none": none
  mcap::Writer writer(compression);
  writer.start(summary.profile, summary.library);
  for (const auto& [name, metadata] : summary.metadata) writer.add_metadata(name, metadata);
  for (const auto& schema : summary.schemas) {
    writer.add_schema(schema.id, schema.name, schema.encoding, schema.data);
  }
  for (const auto& channel : summary.channels) {
    writer.add_channel(channel.id, channel.schema_id, channel.recorded_topic, channel.message_encoding,
                       channel.metadata);
  }
  RecoverResult result;
  reader.for_each_message([&](const MessageView& m) {
    writer.add_message(m.channel.id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data, m.size);
    ++result.messages;
    if (writer.pending().size() > (1u << 20)) write_out(writer);
  });
  writer.finish();
  write_out(writer);
  if (std::fclose(out) != 0) {
    const int err = errno;
    throw std::runtime_error(output + ": close failed: " + std::strerror(err));
  }
  result.was_torn = summary.torn_tail;
  result.valid_end = summary.valid_end;
  return result;
}

}  // namespace teleop::log
