#pragma once
// The parameter lists of the sections both services read (config/fields.hpp): each key, its
// member, unit, rule and meaning written once; the loaders, docs/config.md and the tools
// read them from here.

#include <string>

#include "config/fields.hpp"
#include "link/impairment_fields.hpp"
#include "live/live_config.hpp"
#include "log/recorder.hpp"
#include "passivity/passivity_fields.hpp"
#include "runtime/realtime_loop.hpp"
#include "safety/validation.hpp"
#include "link_config.hpp"
#include "service_options.hpp"

namespace teleop::service {

namespace rule = config::rule;

// `<side>.{vehicle_id, duration_s, log}`.
template <class V>
void fields(V& v, RunConfig& r) {
  v("vehicle_id", r.vehicle_id, "", rule::required(), "which station/vehicle pair (topics teleop/v<N>/...)");
  v("duration_s", r.duration_s, "s", rule::non_negative(), "stop after this long (0: when the device is finished)");
  v("log", r.log, "", rule::any(), "record the session to this MCAP file (\"\": no recording)");
}

// `validation.<stream>`: the motion limits of a received pose stream.
template <class V, class Limits>
void motion_limit_fields(V& v, Limits& l) {
  v("position_abs_max_m", l.position_abs_max_m, "m", rule::positive(), "largest |position| per axis accepted");
  v("linear_speed_max_mps", l.linear_speed_max_mps, "m/s", rule::positive(), "largest |linear velocity| per axis");
  v("angular_speed_max_radps", l.angular_speed_max_radps, "rad/s", rule::positive(), "largest |angular velocity| per axis");
}

// `realtime`: the loop thread.
template <class V>
void fields(V& v, runtime::RealtimeConfig& r) {
  v("rate_hz", r.rate_hz, "Hz", rule::positive(), "loop rate");
  v("fifo_priority", r.fifo_priority, "", rule::in(0, 99), "0: normal scheduling; 1..99: SCHED_FIFO");
  v("lock_memory", r.lock_memory, "", rule::any(), "mlockall the process");
  v("cpu", r.cpu, "", rule::at_least(-1), "pin the loop to this CPU (-1: no affinity)");
}

// An IPv4 or IPv6 literal (no host names: which interface listens must be explicit).
bool is_ip_address(const std::string& text);

// `telemetry.live`: the Foxglove WebSocket server (absent: off).
template <class V>
void fields(V& v, live::LiveConfig& c) {
  v("enabled", c.enabled, "", rule::any(), "serve live telemetry");
  v("bind", c.bind, "", rule::text(is_ip_address, "an IPv4 or IPv6 address (127.0.0.1 = this machine only)"),
    "address the server listens on");
  v("port", c.port, "", rule::in(0, 65535), "TCP port (0: any free port)");
  v("rate_hz", c.rate_hz, "Hz", rule::in_left_open(0, 1000), "per channel");
}

// `telemetry.record`: the MCAP recorder.
template <class V>
void fields(V& v, log::RecorderOptions& o) {
  using log::mcap::Compression;
  v.choice("compression", o.compression,
           {{"none", Compression::kNone}, {"zstd", Compression::kZstd}, {"lz4", Compression::kLz4}},
           "chunk compression (docs/logging.md)");
  v("chunk_size", o.chunk_size, "bytes", rule::in(4096.0, 64.0 * 1024 * 1024), "close a chunk at this size");
  v("flush_interval_ms", o.flush_interval, "ms", rule::in(1, 100), "close the open chunk at least this often");
}

// `link`: the impairment of the outgoing `streams` (absent: perfect) and the release thread.
template <class V>
void fields(V& v, LinkConfig& c, const std::vector<std::string>& streams) {
  v("release_priority", c.release_priority, "", rule::in(0, 99), "SCHED_FIFO priority of the release thread (0: normal)");
  v.section("impair", "per outgoing stream", [&](auto& impair) {
    for (const std::string& stream : streams)
      impair.section(stream.c_str(), "the impairment of this stream", [&](auto& s) {
        link::ImpairmentConfig& i = c.impair[stream];
        fields(s, i);
        s.validate([&](const std::string& where) { link::validate(i, where); });
      });
  });
}

// `validation.writer_handover_s`: how long the session writer must be silent before another
// writer is heard (safety::WriterSession). It must exceed the stream's watchdog timeout, so
// the receiver is in its safe state before a new writer can command it.
template <class V>
void handover_fields(V& v, safety::ReceiveTiming& t, const double& watchdog_s) {
  v("writer_handover_s", config::NanosAsSeconds{t.writer_handover_ns}, "s",
    rule::positive() & rule::above(watchdog_s) & rule::at_most(60.0),
    "a second writer is heard only after the session writer was silent this long");
}

// The sections every service reads the same way, beside `dds` (config/dds_config.hpp): the
// run keys in the side's own section, `realtime` and `telemetry`. `side_extra(visitor)` adds
// that side's own keys to its section.
// `side` nullptr: the telemetry only.
template <class V, class F>
void common_fields(V& v, CommonConfig& c, const char* side, F&& side_extra) {
  if (side) {
    v.required_section(side, "this service's run", [&](auto& s) {
      fields(s, c.run);
      side_extra(s);
    });
  }
  if (side)
    v.section("realtime", "the loop thread (warns and continues where not permitted)",
              [&](auto& s) { fields(s, c.realtime); });
  v.section("telemetry", "live view and recording", [&](auto& t) {
    t.section("live", "Foxglove WebSocket server (docs/live.md)", [&](auto& s) { fields(s, c.live); });
    t.section("record", "MCAP recorder (docs/logging.md)", [&](auto& s) { fields(s, c.record); });
  });
}

template <class V>
void passivity_section(V& v, passivity::PassivityParams& p) {
  v.section(passivity::kSectionKey, "time-domain passivity controller of this side (docs/control.md)",
            [&](auto& s) {
              fields(s, p);
              s.validate([&](const std::string& where) { passivity::validate(p, where); });
            });
}

template <class V>
void link_section(V& v, LinkConfig& c, const std::vector<std::string>& streams) {
  v.section("link", "impairment of outgoing streams (tests, demos)", [&](auto& s) { fields(s, c, streams); });
}

}  // namespace teleop::service
