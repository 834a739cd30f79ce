#pragma once
// The recorded log format's version, and the one table of the channel names and types that
// changed between versions, so log::Reader (and through it teleop-log and teleop-identify)
// presents a log of any version with today's names.
//
// The Recorder writes the version once per file: the MCAP Metadata record "teleop_log" with
// {"format_version": "<n>"}, right after the Header, before any channel. A file without that
// record is of version 1 (written before the record existed).
//
// Renaming a recorded channel's topic, or changing the schema a channel holds, bumps kVersion
// and adds a row below; the payload layout must stay what older files hold (CDR is
// positional). Field names inside a schema need no row: each file embeds its own schema text,
// which is what Foxglove reads, and the C++ readers decode by position.

#include <string>
#include <string_view>

namespace teleop::log::format {

inline constexpr int kVersion = 2;
inline constexpr std::string_view kMetadataName = "teleop_log";
inline constexpr std::string_view kVersionKey = "format_version";

struct ChannelRename {
  int since;  // the first version written with the new names
  std::string_view old_topic, new_topic;
  std::string_view old_schema, new_schema;  // "": the schema is unchanged
};

// In version order, so a name renamed twice follows both rows.
inline constexpr ChannelRename kChannelRenames[] = {
    // 2: one name for the contact wrench; a pose error is its own type, not a Twist.
    {2, "vehicle/contact_wrench_S", "vehicle/wrench_ext_S", "", ""},
    {2, "vehicle/tracking_error_pose_S", "vehicle/tracking_error_pose_S", "teleop_signals::Twist",
     "teleop_signals::PoseError"},
};

// A channel recorded in a file of `version` as (topic, schema_name), with today's names.
inline void to_current(int version, std::string& topic, std::string& schema_name) {
  for (const ChannelRename& r : kChannelRenames) {
    if (version >= r.since || topic != r.old_topic) continue;
    if (!r.old_schema.empty() && schema_name != r.old_schema) continue;
    topic = r.new_topic;
    if (!r.new_schema.empty()) schema_name = r.new_schema;
  }
}

}  // namespace teleop::log::format
