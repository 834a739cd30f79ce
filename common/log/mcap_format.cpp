#include "log/mcap_format.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace teleop::log::mcap {

namespace {

// Slicing-by-8 tables: table[0] is the byte-wise CRC table, table[k][b] the CRC of byte b
// followed by k zero bytes, so eight bytes are folded per step. The writer thread hashes
// every chunk (uncompressed) and the data section: ~4x faster than byte-wise matters there.
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;
constexpr CrcTables make_crc_tables() {
  CrcTables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}
constexpr CrcTables kCrc = make_crc_tables();

std::uint32_t load_le32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
         std::uint32_t{p[3]} << 24;
}

// Reserves a record prefix; returns where its length goes, filled in by end_record().
std::size_t begin_record(std::vector<std::uint8_t>& out, Opcode opcode) {
  put_u8(out, opcode);
  const std::size_t at = out.size();
  put_u64(out, 0);
  return at;
}

void end_record(std::vector<std::uint8_t>& out, std::size_t length_at) {
  const std::uint64_t length = out.size() - (length_at + 8);
  for (int i = 0; i < 8; ++i) out[length_at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void put_metadata(std::vector<std::uint8_t>& out, const Metadata& metadata) {
  const std::size_t at = out.size();
  put_u32(out, 0);
  for (const auto& [key, value] : metadata) {
    put_string(out, key);
    put_string(out, value);
  }
  const auto length = static_cast<std::uint32_t>(out.size() - (at + 4));
  for (int i = 0; i < 4; ++i) out[at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t c = ~crc;
  for (; size >= 8; data += 8, size -= 8) {
    const std::uint32_t lo = load_le32(data) ^ c, hi = load_le32(data + 4);
    c = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^
        kCrc[4][lo >> 24] ^ kCrc[3][hi & 0xFFu] ^ kCrc[2][(hi >> 8) & 0xFFu] ^
        kCrc[1][(hi >> 16) & 0xFFu] ^ kCrc[0][hi >> 24];
  }
  for (; size > 0; ++data, --size) c = kCrc[0][(c ^ *data) & 0xFFu] ^ (c >> 8);
  return ~c;
}

void put_u8(std::vector<std::uint8_t>& out, std::uint8_t v) { out.push_back(v); }
void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_string(std::vector<std::uint8_t>& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

Writer::Writer(Compression compression, std::size_t chunk_size)
    : compressor_(compression), chunk_size_(chunk_size) {
  if (chunk_size_ == 0) throw std::invalid_argument("mcap: chunk size 0");
  pending_.reserve(1 << 20);
  chunk_.reserve(chunk_size_ + 1024);
}

void Writer::start(std::string_view profile, std::string_view library) {
  pending_.insert(pending_.end(), std::begin(kMagic), std::end(kMagic));
  const auto at = begin_record(pending_, kHeader);
  put_string(pending_, profile);
  put_string(pending_, library);
  end_record(pending_, at);
}

void Writer::add_metadata(std::string_view name, const Metadata& metadata) {
  const std::uint64_t offset = bytes_produced();
  const auto at = begin_record(pending_, kMetadata);
  put_string(pending_, name);
  put_metadata(pending_, metadata);
  end_record(pending_, at);
  metadata_indexes_.push_back({offset, bytes_produced() - offset, std::string(name)});
}

void Writer::add_schema(std::uint16_t id, std::string_view name, std::string_view encoding,
                        std::string_view data) {
  if (id == 0) throw std::invalid_argument("mcap: schema id 0 is reserved");
  for (const auto& s : schemas_) {
    if (s.id == id) throw std::invalid_argument("mcap: duplicate schema id " + std::to_string(id));
  }
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  const auto at = begin_record(pending_, kSchema);
  put_u16(pending_, id);
  put_string(pending_, name);
  put_string(pending_, encoding);
  put_string(pending_, data);  // bytes: uint32 length + bytes, same layout as a string
  end_record(pending_, at);
}

void Writer::add_channel(std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                         std::string_view message_encoding, const Metadata& metadata) {
  if (find_channel(id)) throw std::invalid_argument("mcap: duplicate channel id " + std::to_string(id));
  ChannelRecord channel{id, schema_id, std::string(topic), std::string(message_encoding), metadata, 0, 1, {}};
  channels_.push_back(std::move(channel));
  const auto at = begin_record(pending_, kChannel);
  put_u16(pending_, id);
  put_u16(pending_, schema_id);
  put_string(pending_, topic);
  put_string(pending_, message_encoding);
  put_metadata(pending_, metadata);
  end_record(pending_, at);
}

Writer::ChannelRecord* Writer::find_channel(std::uint16_t id) noexcept {
  for (auto& c : channels_) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

void Writer::add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                         std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  ChannelRecord* channel = find_channel(channel_id);
  if (!channel) throw std::invalid_argument("mcap: message on unknown channel " + std::to_string(channel_id));
  if (sequence == 0) sequence = channel->next_sequence++;
  ++channel->message_count;
  if (message_count_ == 0 || log_time_ns < start_time_) start_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_time_) end_time_ = log_time_ns;
  ++message_count_;
  if (chunk_messages_ == 0 || log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
  if (chunk_messages_ == 0 || log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  ++chunk_messages_;
  channel->index.emplace_back(log_time_ns, chunk_.size());
  put_u8(chunk_, kMessage);
  put_u64(chunk_, 2 + 4 + 8 + 8 + size);
  put_u16(chunk_, channel_id);
  put_u32(chunk_, sequence);
  put_u64(chunk_, log_time_ns);
  put_u64(chunk_, publish_time_ns);
  chunk_.insert(chunk_.end(), data, data + size);
  if (chunk_.size() >= chunk_size_) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_messages_ == 0) return;
  ChunkIndexRecord index{chunk_start_, chunk_end_, bytes_produced(), 0, {}, 0, 0, chunk_.size()};
  const auto at = begin_record(pending_, kChunk);
  put_u64(pending_, chunk_start_);
  put_u64(pending_, chunk_end_);
  put_u64(pending_, chunk_.size());
  put_u32(pending_, crc32_update(0, chunk_.data(), chunk_.size()));
  put_string(pending_, compression_name(compressor_.compression()));
  const std::size_t records_at = pending_.size();
  put_u64(pending_, 0);
  compressor_.compress(chunk_.data(), chunk_.size(), pending_);
  index.compressed_size = pending_.size() - (records_at + 8);
  for (int i = 0; i < 8; ++i) {
    pending_[records_at + i] = static_cast<std::uint8_t>(index.compressed_size >> (8 * i));
  }
  end_record(pending_, at);
  index.length = bytes_produced() - index.offset;
  write_message_indexes(index);
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_ = 0;
}

// One MessageIndex per channel with messages in the chunk, right after it (the spec's order).
void Writer::write_message_indexes(ChunkIndexRecord& chunk) {
  const std::uint64_t begin = bytes_produced();
  for (auto& c : channels_) {
    if (c.index.empty()) continue;
    chunk.message_index_offsets.emplace_back(c.id, bytes_produced());
    const auto at = begin_record(pending_, kMessageIndex);
    put_u16(pending_, c.id);
    put_u32(pending_, static_cast<std::uint32_t>(c.index.size() * 16));
    for (const auto& [time, offset] : c.index) {
      put_u64(pending_, time);
      put_u64(pending_, offset);
    }
    end_record(pending_, at);
    c.index.clear();
  }
  chunk.message_index_length = bytes_produced() - begin;
}

void Writer::hash_data_section() noexcept {
  if (finished_) return;
  data_crc_ = crc32_update(data_crc_, pending_.data() + hashed_, pending_.size() - hashed_);
  hashed_ = pending_.size();
}

void Writer::consume_pending() noexcept {
  hash_data_section();
  consumed_ += pending_.size();
  pending_.clear();
  hashed_ = 0;
}

void Writer::finish() {
  if (finished_) return;
  close_chunk();
  hash_data_section();  // the data section is everything before DataEnd, magic included
  finished_ = true;
  const auto at = begin_record(pending_, kDataEnd);
  put_u32(pending_, data_crc_);
  end_record(pending_, at);
  write_summary_records();
}

void Writer::write_summary_schemas() {
  for (const auto& s : schemas_) {
    const auto at = begin_record(pending_, kSchema);
    put_u16(pending_, s.id);
    put_string(pending_, s.name);
    put_string(pending_, s.encoding);
    put_string(pending_, s.data);
    end_record(pending_, at);
  }
}

void Writer::write_summary_channels() {
  for (const auto& c : channels_) {
    const auto at = begin_record(pending_, kChannel);
    put_u16(pending_, c.id);
    put_u16(pending_, c.schema_id);
    put_string(pending_, c.topic);
    put_string(pending_, c.message_encoding);
    put_metadata(pending_, c.metadata);
    end_record(pending_, at);
  }
}

void Writer::write_statistics() {
  const auto at = begin_record(pending_, kStatistics);
  put_u64(pending_, message_count_);
  put_u16(pending_, static_cast<std::uint16_t>(schemas_.size()));
  put_u32(pending_, static_cast<std::uint32_t>(channels_.size()));
  put_u32(pending_, 0);  // attachments
  put_u32(pending_, static_cast<std::uint32_t>(metadata_indexes_.size()));
  put_u32(pending_, static_cast<std::uint32_t>(chunk_indexes_.size()));
  put_u64(pending_, start_time_);
  put_u64(pending_, end_time_);
  put_u32(pending_, static_cast<std::uint32_t>(channels_.size() * (2 + 8)));
  for (const auto& c : channels_) {
    put_u16(pending_, c.id);
    put_u64(pending_, c.message_count);
  }
  end_record(pending_, at);
}

void Writer::write_chunk_indexes() {
  for (const auto& c : chunk_indexes_) {
    const auto at = begin_record(pending_, kChunkIndex);
    put_u64(pending_, c.start_time);
    put_u64(pending_, c.end_time);
    put_u64(pending_, c.offset);
    put_u64(pending_, c.length);
    put_u32(pending_, static_cast<std::uint32_t>(c.message_index_offsets.size() * (2 + 8)));
    for (const auto& [channel, offset] : c.message_index_offsets) {
      put_u16(pending_, channel);
      put_u64(pending_, offset);
    }
    put_u64(pending_, c.message_index_length);
    put_string(pending_, compression_name(compressor_.compression()));
    put_u64(pending_, c.compressed_size);
    put_u64(pending_, c.uncompressed_size);
    end_record(pending_, at);
  }
}

void Writer::write_metadata_indexes() {
  for (const auto& m : metadata_indexes_) {
    const auto at = begin_record(pending_, kMetadataIndex);
    put_u64(pending_, m.offset);
    put_u64(pending_, m.length);
    put_string(pending_, m.name);
    end_record(pending_, at);
  }
}

// The summary section (schemas, channels, statistics, chunk and metadata indexes), its offsets and the
// footer, with the trailing magic.
void Writer::write_summary_records() {
  const std::uint64_t summary_start = bytes_produced();
  const std::size_t summary_begin = pending_.size();
  struct Group {
    Opcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  // Runs `write` and records the summary offset of what it wrote, if anything.
  auto group = [&](Opcode opcode, void (Writer::*write)()) {
    const std::uint64_t start = bytes_produced();
    (this->*write)();
    if (bytes_produced() > start) groups.push_back({opcode, start, bytes_produced() - start});
  };
  group(kSchema, &Writer::write_summary_schemas);
  group(kChannel, &Writer::write_summary_channels);
  group(kStatistics, &Writer::write_statistics);
  group(kChunkIndex, &Writer::write_chunk_indexes);
  group(kMetadataIndex, &Writer::write_metadata_indexes);

  const std::uint64_t summary_offset_start = bytes_produced();
  for (const auto& g : groups) {
    const auto at = begin_record(pending_, kSummaryOffset);
    put_u8(pending_, g.opcode);
    put_u64(pending_, g.start);
    put_u64(pending_, g.length);
    end_record(pending_, at);
  }

  put_u8(pending_, kFooter);
  put_u64(pending_, 8 + 8 + 4);
  put_u64(pending_, summary_start);
  put_u64(pending_, summary_offset_start);
  // The summary CRC covers the summary start through the footer's summary_offset_start.
  const std::uint32_t summary_crc =
      crc32_update(0, pending_.data() + summary_begin, pending_.size() - summary_begin);
  put_u32(pending_, summary_crc);
  pending_.insert(pending_.end(), std::begin(kMagic), std::end(kMagic));
}

}  // namespace teleop::log::mcap
