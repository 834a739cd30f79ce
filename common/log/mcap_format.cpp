#include "log/mcap_format.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace teleop::log::mcap {

namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();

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
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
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

Writer::Writer() { pending_.reserve(1 << 20); }

void Writer::start(std::string_view profile, std::string_view library) {
  pending_.insert(pending_.end(), std::begin(kMagic), std::end(kMagic));
  const auto at = begin_record(pending_, kHeader);
  put_string(pending_, profile);
  put_string(pending_, library);
  end_record(pending_, at);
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
  ChannelRecord channel{id, schema_id, std::string(topic), std::string(message_encoding), metadata};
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
  put_u8(pending_, kMessage);
  put_u64(pending_, 2 + 4 + 8 + 8 + size);
  put_u16(pending_, channel_id);
  put_u32(pending_, sequence);
  put_u64(pending_, log_time_ns);
  put_u64(pending_, publish_time_ns);
  pending_.insert(pending_.end(), data, data + size);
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
  hash_data_section();  // the data section is everything before DataEnd, magic included
  finished_ = true;
  auto at = begin_record(pending_, kDataEnd);
  put_u32(pending_, data_crc_);
  end_record(pending_, at);

  const std::uint64_t summary_start = bytes_produced();
  const std::size_t summary_begin = pending_.size();
  struct Group {
    Opcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;

  std::uint64_t group_start = bytes_produced();
  for (const auto& s : schemas_) {
    at = begin_record(pending_, kSchema);
    put_u16(pending_, s.id);
    put_string(pending_, s.name);
    put_string(pending_, s.encoding);
    put_string(pending_, s.data);
    end_record(pending_, at);
  }
  if (!schemas_.empty()) groups.push_back({kSchema, group_start, bytes_produced() - group_start});

  group_start = bytes_produced();
  for (const auto& c : channels_) {
    at = begin_record(pending_, kChannel);
    put_u16(pending_, c.id);
    put_u16(pending_, c.schema_id);
    put_string(pending_, c.topic);
    put_string(pending_, c.message_encoding);
    put_metadata(pending_, c.metadata);
    end_record(pending_, at);
  }
  if (!channels_.empty()) groups.push_back({kChannel, group_start, bytes_produced() - group_start});

  group_start = bytes_produced();
  at = begin_record(pending_, kStatistics);
  put_u64(pending_, message_count_);
  put_u16(pending_, static_cast<std::uint16_t>(schemas_.size()));
  put_u32(pending_, static_cast<std::uint32_t>(channels_.size()));
  put_u32(pending_, 0);  // attachments
  put_u32(pending_, 0);  // metadata
  put_u32(pending_, 0);  // chunks
  put_u64(pending_, start_time_);
  put_u64(pending_, end_time_);
  put_u32(pending_, static_cast<std::uint32_t>(channels_.size() * (2 + 8)));
  for (const auto& c : channels_) {
    put_u16(pending_, c.id);
    put_u64(pending_, c.message_count);
  }
  end_record(pending_, at);
  groups.push_back({kStatistics, group_start, bytes_produced() - group_start});

  const std::uint64_t summary_offset_start = bytes_produced();
  for (const auto& g : groups) {
    at = begin_record(pending_, kSummaryOffset);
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
