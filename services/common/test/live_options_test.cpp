// telemetry.live and telemetry.record in a service config, and SessionLog starting (or not)
// the live view.
#include <gtest/gtest.h>

#include <unistd.h>

#include "config/yaml_map.hpp"
#include "service_options.hpp"
#include "session_log.hpp"

namespace teleop::service {
namespace {

live::LiveConfig load(const std::string& yaml) {
  const auto root = config::Map::from_string(yaml, "vehicle.yaml");
  auto c = load_live(root);
  root.finish();  // every key of the section was read (strict loading)
  return c;
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LiveOptions, AbsentSectionMeansOffOnLoopback) {
  const auto c = load("{}\n");
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.bind, "127.0.0.1");
}

TEST(LiveOptions, ReadsEveryKey) {
  const auto c = load("telemetry:\n  live: {enabled: true, bind: '::1', port: 9000, rate_hz: 20}\n");
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.bind, "::1");
  EXPECT_EQ(c.port, 9000);
  EXPECT_EQ(c.rate_hz, 20.0);
}

TEST(LiveOptions, BadValuesNameFileKeyValueAndRule) {
  const struct {
    const char* live;
    const char* message;
  } cases[] = {
      {"{rate_hz: 0}", "vehicle.yaml: 'telemetry.live.rate_hz' = 0 must be in (0, 1000]"},
      {"{port: 70000}", "vehicle.yaml: 'telemetry.live.port' = 70000 must be in [0, 65535]"},
      {"{bind: localhost}",
       "vehicle.yaml: 'telemetry.live.bind' = 'localhost' must be an IPv4 or IPv6 address (127.0.0.1 = this machine only)"},
      {"{enabled: true, colour: red}", "vehicle.yaml: unknown key 'telemetry.live.colour'"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(error_of(std::string("telemetry:\n  live: ") + c.live + "\n"), c.message) << c.live;
  }
}

// telemetry.record: the recorder's chunking and compression (docs/logging.md).
log::RecorderOptions load_rec(const std::string& yaml) {
  const auto root = config::Map::from_string(yaml, "vehicle.yaml");
  auto o = load_record(root);
  root.finish();
  return o;
}

TEST(RecordOptions, AbsentSectionKeepsTheRecordersDefaultsEveryKeyIsRead) {
  const log::RecorderOptions defaults;
  const auto d = load_rec("{}\n");
  EXPECT_EQ(d.compression, defaults.compression);
  EXPECT_EQ(d.chunk_size, defaults.chunk_size);
  EXPECT_EQ(d.flush_interval, defaults.flush_interval);
  const auto o = load_rec("telemetry:\n  record: {compression: lz4, chunk_size: 65536, flush_interval_ms: 20}\n");
  EXPECT_EQ(o.compression, log::mcap::Compression::kLz4);
  EXPECT_EQ(o.chunk_size, 65536u);
  EXPECT_EQ(o.flush_interval, std::chrono::milliseconds(20));
  EXPECT_EQ(load_rec("telemetry:\n  record: {compression: none}\n").compression, log::mcap::Compression::kNone);
}

TEST(RecordOptions, BadValuesNameFileKeyValueAndRule) {
  const struct {
    const char* record;
    const char* message;
  } cases[] = {
      {"{compression: gzip}", "vehicle.yaml: 'telemetry.record.compression' = 'gzip' must be one of none | zstd | lz4"},
      {"{chunk_size: 100}", "vehicle.yaml: 'telemetry.record.chunk_size' = 100 must be in [4096, 67108864]"},
      {"{flush_interval_ms: 500}", "vehicle.yaml: 'telemetry.record.flush_interval_ms' = 500 must be in [1, 100]"},
  };
  for (const auto& c : cases) {
    std::string what = "(no error)";
    try {
      load_rec(std::string("telemetry:\n  record: ") + c.record + "\n");
    } catch (const config::ConfigError& e) {
      what = e.what();
    }
    EXPECT_EQ(what, c.message) << c.record;
  }
}

TEST(SessionLogLive, PortInUseDisablesOnlyTheLiveView) {
  live::LiveConfig c;
  c.enabled = true;
  c.port = 0;
  const auto holder = live::LiveServer::start(c, "holder");
  c.port = holder->port();
  char dir[] = "/tmp/live_options_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/x.mcap";
  SessionLog slog(path, c, "vehicle");
  EXPECT_TRUE(slog.active());
  EXPECT_EQ(slog.live_server(), nullptr);
  const auto ch = slog.channel<log::signals::Wrench>("vehicle/wrench_ext_S");
  slog.wrench(ch, 1, math::Vec6::Ones());
  slog.close();
  EXPECT_EQ(slog.status(), "recording to " + path + ": 1 samples, 0 dropped; live view off (live view: cannot listen on 127.0.0.1:" +
                               std::to_string(c.port) + ": Address already in use)");
  ::unlink(path.c_str());
  ::rmdir(dir);
}

TEST(SessionLogLive, LiveWithoutALogPathStillFeedsTheServer) {
  live::LiveConfig c;
  c.enabled = true;
  c.port = 0;
  SessionLog slog("", c, "vehicle");
  ASSERT_NE(slog.live_server(), nullptr);
  EXPECT_TRUE(slog.active());
  EXPECT_EQ(slog.status().rfind("not recording; live view on 127.0.0.1:", 0), 0u) << slog.status();
}

}  // namespace
}  // namespace teleop::service
