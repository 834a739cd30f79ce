#pragma once
// Writes a log of format version 1 (log/format.hpp), as recorders wrote them before the
// version record existed: no "teleop_log" metadata, the channel topics and schema names of
// before every rename in format::kChannelRenames. The payloads are copied unchanged (renames
// never change a layout). For the tests that older logs still read.

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

#include "log/format.hpp"
#include "log/mcap_format.hpp"
#include "log/reader.hpp"

namespace teleop::log::test {

// Undoes the renames (newest first) on a channel of today's names.
inline void to_version_1(std::string& topic, std::string& schema_name) {
  for (auto r = std::rbegin(format::kChannelRenames); r != std::rend(format::kChannelRenames); ++r) {
    if (topic != r->new_topic) continue;
    if (!r->new_schema.empty() && schema_name != r->new_schema) continue;
    topic = r->old_topic;
    if (!r->old_schema.empty()) schema_name = r->old_schema;
  }
}

// Rewrites `in` (a file of today's format) into `out` as a version-1 file, uncompressed.
inline void write_as_version_1(const std::string& in, const std::string& out) {
  Reader reader(in);
  const FileSummary s = reader.summary();
  mcap::Writer w;
  w.start(s.profile, s.library);
  std::map<std::string, std::uint16_t> schema_id;  // by name
  std::uint16_t last_id = 0;
  for (const auto& schema : s.schemas) {
    w.add_schema(schema.id, schema.name, schema.encoding, schema.data);
    schema_id[schema.name] = schema.id;
    last_id = std::max(last_id, schema.id);
  }
  for (const auto& c : s.channels) {
    std::string topic = c.topic, schema_name = c.schema_name;
    to_version_1(topic, schema_name);
    if (!schema_id.count(schema_name)) {  // a schema only older files named: same text
      for (const auto& schema : s.schemas)
        if (schema.id == c.schema_id) w.add_schema(++last_id, schema_name, schema.encoding, schema.data);
      schema_id[schema_name] = last_id;
    }
    w.add_channel(c.id, schema_id[schema_name], topic, c.message_encoding, c.metadata);
  }
  reader.for_each_message([&](const MessageView& m) {
    w.add_message(m.channel.id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data, m.size);
  });
  w.finish();
  std::FILE* f = std::fopen(out.c_str(), "wb");
  if (!f) throw std::runtime_error(out + ": cannot open for writing");
  const auto& bytes = w.pending();
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(out + ": write failed");
}

}  // namespace teleop::log::test
