// The live view end to end with the real npm client: live_feed records a scripted push
// against the wall at 1 kHz through SessionLog with the Foxglove WebSocket server on;
// tests/tools/live_client.mjs (@foxglove/ws-protocol + @foxglove/omgidl-serialization)
// receives the advertisements, subscribes and decodes with the advertised schema text.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// From live_feed.cpp's script: push force [N], approach speed [m/s], contact time [s].
constexpr double kPush_N = 8.0;
constexpr double kRate_hz = 50.0;  // LiveConfig default

// A child process whose stdout we read (popen), started at construction; its stderr goes to
// the test's stderr.
class Process {
 public:
  explicit Process(const std::string& command) : pipe_(::popen(command.c_str(), "r")) {}
  ~Process() { wait(); }
  std::string line() {
    char buffer[256];
    return pipe_ && std::fgets(buffer, sizeof buffer, pipe_) ? buffer : "";
  }
  // Everything up to exit, and the exit code.
  std::string rest(int* exit_code = nullptr) {
    std::string out;
    char buffer[4096];
    std::size_t n;
    while (pipe_ && (n = std::fread(buffer, 1, sizeof buffer, pipe_)) > 0) out.append(buffer, n);
    const int code = wait();
    if (exit_code) *exit_code = code;
    return out;
  }

 private:
  int wait() {
    if (!pipe_) return -1;
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::FILE* pipe_;
};

struct Feed {
  std::unique_ptr<Process> process;
  std::string url;
};

// The feed's script starts once `clients` connections were accepted or refused.
Feed start_feed(double duration_s, int clients, const std::string& extra = "") {
  Feed f;
  f.process = std::make_unique<Process>(std::string(TELEOP_LIVE_FEED) + " --duration " +
                                        std::to_string(duration_s) + " --clients " + std::to_string(clients) + " " +
                                        extra);
  const std::string first = f.process->line();
  unsigned port = 0;
  if (std::sscanf(first.c_str(), "port %u", &port) == 1) f.url = "ws://127.0.0.1:" + std::to_string(port);
  return f;
}

std::unique_ptr<Process> start_client(const std::string& url, double seconds, const std::string& extra) {
  return std::make_unique<Process>(std::string("'") + TELEOP_NODE + "' '" + TELEOP_LIVE_CLIENT + "' " + url +
                                   " --seconds " + std::to_string(seconds) + " " + extra);
}

json parse(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << text;
  return j;
}

class LiveView : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(TELEOP_NODE).find('/') == std::string::npos) GTEST_SKIP() << "node not installed";
    ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(TELEOP_LIVE_CLIENT).parent_path() /
                                        "node_modules/@foxglove/ws-protocol"))
        << "run `npm ci` in tests/tools (deploy/setup.sh does it)";
  }
};

const char* kFeedback = "teleop/v1/feedback/sent";
const char* kPose = "vehicle/pose_W";
const char* kTf = "vehicle/tf";
const char* kArrow = "vehicle/scene/contact_force";
const char* kWall = "vehicle/scene/structure";
constexpr double kArrow_m_per_N = 0.05;  // scene::wrench_arrow's default scale

// Rate of a decoded stream from its first and last stamp; decimation runs on log time, so
// over a window of ~2 s one sample of quantisation is 1 %; the 10 % tolerance is for a loop
// on this loaded 2-core machine being descheduled near the window's edges.
double stamp_ns(const json& sample, const char* stamp_path) {
  const json& s = sample.at(json::json_pointer(stamp_path));
  return s.is_object() ? 1e9 * s["sec"].get<double>() + s["nsec"].get<double>() : s.get<double>();
}

// `stamp_path` points at an int64 [ns] or a foxglove Time {sec, nsec}.
void expect_rate(const json& received, const std::string& topic, const char* stamp_path,
                 double rate_hz = kRate_hz) {
  const auto& samples = received.at(topic).at("samples");
  ASSERT_GE(samples.size(), 20u) << topic;
  const auto stamp = [&](const json& s) { return stamp_ns(s, stamp_path); };
  const double span_s = 1e-9 * (stamp(samples.back()) - stamp(samples.front()));
  const double rate = static_cast<double>(samples.size() - 1) / span_s;
  EXPECT_NEAR(rate, rate_hz, 0.1 * rate_hz) << topic << ": " << samples.size() << " over " << span_s << " s";
}

TEST_F(LiveView, RealClientDecodesFeedbackPoseAnd3DChannels) {
  Feed feed = start_feed(3.0, 1);
  ASSERT_FALSE(feed.url.empty());
  auto client = start_client(feed.url, 2.8,
                             std::string("--topics ") + kFeedback + "," + kPose + "," + kTf + "," + kArrow + "," + kWall);
  int code = -1;
  const json out = parse(client->rest(&code));
  ASSERT_EQ(code, 0) << out.dump();
  const json summary = parse(feed.process->rest());

  EXPECT_EQ(out["subprotocol"], "foxglove.websocket.v1");
  EXPECT_EQ(out["serverName"], "live_feed");
  std::vector<std::string> topics;
  for (const auto& c : out["advertised"]) {
    topics.push_back(c["topic"]);
    EXPECT_EQ(c["encoding"], "cdr");
    EXPECT_EQ(c["schemaEncoding"], "omgidl");
  }
  EXPECT_EQ(topics, (std::vector<std::string>{kFeedback, kPose, "vehicle/wrench_ext_S", kTf, kArrow, kWall,
                                              "vehicle/scene/tool"}));
  const json& rx = out["received"];
  EXPECT_FALSE(rx.contains("vehicle/wrench_ext_S"));  // not subscribed: nothing sent
  EXPECT_EQ(rx[kFeedback]["schemaName"], "teleop_msgs::Feedback");
  expect_rate(rx, kFeedback, "/header/stamp_ns");
  expect_rate(rx, kPose, "/stamp_ns");

  // The pose moves: approach in x, then slide in y (live_feed: 0.5 m/s until 1 s, then y).
  const auto& poses = rx[kPose]["samples"];
  EXPECT_GT(poses.back()["p"][0].get<double>() - poses.front()["p"][0].get<double>(), 0.2);
  EXPECT_GT(poses.back()["p"][1].get<double>(), 0.05);
  // The contact force reaches the push exactly (8 * clamp(.., 1) is exact in binary).
  double max_force = 0;
  bool contact_seen = false;
  for (const auto& f : rx[kFeedback]["samples"]) {
    max_force = std::max(max_force, f["wrench_ext_S"][0].get<double>());
    contact_seen |= f["in_contact"].get<bool>();
  }
  EXPECT_EQ(max_force, kPush_N);
  EXPECT_TRUE(contact_seen);
  EXPECT_EQ(summary["dropped"], 0);
  EXPECT_EQ(summary["live"]["queue_drops"], 0);

  // The 3D channels, in Foxglove's own schemas: W -> S moves like the pose; the arrow at the
  // tip grows to the push; the wall cube stands in W.
  EXPECT_EQ(rx[kTf]["schemaName"], "foxglove::FrameTransforms");
  expect_rate(rx, kTf, "/transforms/0/timestamp");  // recorded at 100 Hz, offered at 50
  const auto& tfs = rx[kTf]["samples"];
  const json& first_tf = tfs.front()["transforms"];
  ASSERT_EQ(first_tf.size(), 3u);
  EXPECT_EQ(first_tf[0]["parent_frame_id"], "W");
  EXPECT_EQ(first_tf[0]["child_frame_id"], "S");
  EXPECT_EQ(first_tf[1]["child_frame_id"], "Sref");
  EXPECT_EQ(first_tf[2]["parent_frame_id"], "S");
  EXPECT_EQ(first_tf[2]["child_frame_id"], "tip");
  EXPECT_GT(tfs.back()["transforms"][0]["translation"]["x"].get<double>() - first_tf[0]["translation"]["x"].get<double>(), 0.2);
  EXPECT_EQ(rx[kArrow]["schemaName"], "foxglove::SceneUpdate");
  double longest = 0;
  for (const auto& u : rx[kArrow]["samples"]) {
    ASSERT_EQ(u["entities"].size(), 1u);
    EXPECT_EQ(u["entities"][0]["frame_id"], "S");
    longest = std::max(longest, u["entities"][0]["arrows"][0]["shaft_length"].get<double>());
  }
  EXPECT_NEAR(longest, kPush_N * kArrow_m_per_N, 1e-12);  // 8 N * 0.05 m/N, one rounding
  // Latched: recorded once at the start, handed over once whenever the client subscribed.
  ASSERT_EQ(rx[kWall]["count"].get<int>(), 1);
  const json& wall = rx[kWall]["samples"][0]["entities"][0];
  EXPECT_EQ(wall["frame_id"], "W");
  EXPECT_EQ(wall["cubes"][0]["size"], json({{"x", 0.02}, {"y", 2.0}, {"z", 2.0}}));
}

// The recorded MCAP of the same run: Foxglove's decoder reads every channel (omgidl_decode
// exits 1 on the first schema or message it cannot decode) and the 3D channels are there.
// The real vehicle service (its node records the channels; the live server serves them)
// with a real station pushing it against the wall, both over Cyclone DDS on loopback.
TEST_F(LiveView, RunningVehicleServesFeedbackAnd3DChannels) {
  const std::string dir = std::filesystem::temp_directory_path() / ("live_vehicle_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string overlay = dir + "/live.yaml";
  std::FILE* f = std::fopen(overlay.c_str(), "w");
  std::fputs("telemetry: {live: {enabled: true, port: 0}}\n", f);  // an ephemeral port, printed
  std::fclose(f);
  const std::string src = TELEOP_SOURCE_DIR;
  const std::string common = " --vendor cyclonedds --domain 139 ";
  Process vehicle(std::string(TELEOP_VEHICLE) + " --config " + src + "/deploy/config/vehicle.yaml --config " + overlay +
                  common + "--world " + src + "/tests/integration/scenarios/push_short.world.yaml --duration 14 2>&1");
  std::string url;
  for (std::string line = vehicle.line(); !line.empty() && url.empty(); line = vehicle.line()) {
    const auto at = line.find("ws://");
    if (at != std::string::npos) url = line.substr(at, line.find_first_of(" \n", at) - at);
  }
  ASSERT_FALSE(url.empty()) << "the vehicle did not announce its live view";
  Process station(std::string(TELEOP_STATION) + " --config " + src + "/deploy/config/station.yaml" + common +
                  "--scenario " + src + "/tests/integration/scenarios/push_short.yaml --duration 10 > /dev/null 2>&1");
  // Approach from ~1 s (arming), contact after ~5 s of approach, then the 6 N push.
  auto client = start_client(url, 9.0,
                             std::string("--topics ") + kFeedback + "," + kPose + "," + kTf + "," + kArrow + "," + kWall);
  int code = -1;
  const json out = parse(client->rest(&code));
  ASSERT_EQ(code, 0) << out.dump();
  EXPECT_EQ(out["subprotocol"], "foxglove.websocket.v1");
  const json& rx = out["received"];
  expect_rate(rx, kFeedback, "/header/stamp_ns");
  const auto& poses = rx[kPose]["samples"];
  ASSERT_FALSE(poses.empty());
  const double moved = poses.back()["p"][0].get<double>() - poses.front()["p"][0].get<double>();
  double max_push = 0;
  for (const auto& fb : rx[kFeedback]["samples"]) max_push = std::max(max_push, -fb["wrench_ext_S"][0].get<double>());
  double longest_arrow = 0;
  for (const auto& u : rx[kArrow]["samples"])
    for (const auto& a : u["entities"][0]["arrows"]) longest_arrow = std::max(longest_arrow, a["shaft_length"].get<double>());
  std::printf("[figures] running vehicle: moved %.3f m along x, max push %.2f N, arrow %.3f m\n", moved, max_push,
              longest_arrow);
  EXPECT_GT(moved, 0.2);        // the 0.4 m approach, mostly
  EXPECT_GT(max_push, 5.0);     // the operator's 6 N push reached through contact
  EXPECT_GT(longest_arrow, 0.2);  // 0.05 m/N x > 5 N
  const auto& tf = rx[kTf]["samples"];
  ASSERT_FALSE(tf.empty());
  EXPECT_EQ(tf[0]["transforms"][0]["child_frame_id"], "S");
  EXPECT_EQ(tf[0]["transforms"][1]["child_frame_id"], "Sref");
  // The wall, recorded once at the vehicle's first cycle (latched), reaches the client anyway.
  ASSERT_EQ(rx[kWall]["count"].get<int>(), 1) << out.dump();
  EXPECT_EQ(rx[kWall]["samples"][0]["entities"][0]["frame_id"], "W");
  std::filesystem::remove_all(dir);
}

TEST_F(LiveView, RecordedLogDecodesWithFoxglovesDecoderIncluding3DChannels) {
  char dir[] = "/tmp/live_view_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/vehicle.mcap";
  Process feed(std::string(TELEOP_LIVE_FEED) + " --duration 1 --clients 0 --log " + path);
  int code = -1;
  feed.rest(&code);
  ASSERT_EQ(code, 0);
  Process decode(std::string("'") + TELEOP_NODE + "' '" +
                 (std::filesystem::path(TELEOP_LIVE_CLIENT).parent_path() / "omgidl_decode.mjs").string() + "' " + path);
  const json out = parse(decode.rest(&code));
  ASSERT_EQ(code, 0) << out.dump();
  EXPECT_EQ(out.size(), 7u);
  EXPECT_EQ(out[kFeedback]["count"], 1000);  // 1 s at 1 kHz
  EXPECT_EQ(out[kTf]["schemaName"], "foxglove::FrameTransforms");
  EXPECT_EQ(out[kTf]["count"], 100);
  EXPECT_EQ(out[kArrow]["count"], 50);
  EXPECT_EQ(out[kWall]["schemaName"], "foxglove::SceneUpdate");
  EXPECT_EQ(out["vehicle/scene/tool"]["last"]["entities"][0]["cylinders"][0]["size"]["z"], 0.6);
  std::filesystem::remove_all(dir);
}

// One row per misbehaviour, the server's answer beside it. All run at once, next to a good
// client that must keep receiving at the configured rate.
// A dropped client may see 1006 instead of the server's 1008: the server closes while the
// client's unread flood is still in its socket, so the kernel resets the connection and the
// client loses what was in flight (its last status messages too). The server's counters say
// why it dropped them (checked below).
struct BadCase {
  const char* mode;
  const char* status;      // expected error status text ("" = none expected)
  bool dropped;            // expected to be disconnected by the server
  const char* error;       // expected client-side error ("" = none)
};
const BadCase kBadCases[] = {
    {"malformed", "malformed JSON", false, ""},
    {"unknown-op", "unsupported op 'launch'", false, ""},
    {"unknown-channel", "subscribe: unknown channel id 999999", false, ""},
    {"binary", "binary client messages are not supported", false, ""},
    {"errors", "", true, ""},
    {"flood", "", true, ""},
    {"no-subprotocol", "", false, "handshake refused: HTTP 400"},
};

TEST_F(LiveView, BadClientsGetErrorsOrAreDroppedOthersUnaffected) {
  // 6 s: long enough for every bad connection to be answered even when the client process
  // is starved for seconds on a loaded machine (its window starts at the advertisement).
  Feed feed = start_feed(6.0, 1 + static_cast<int>(std::size(kBadCases)));
  ASSERT_FALSE(feed.url.empty());
  // The good client stays until the feed ends and the server says goodbye (1001).
  auto good = start_client(feed.url, 30.0, std::string("--topics ") + kPose);
  std::string modes;
  for (const auto& c : kBadCases) modes += (modes.empty() ? "" : ",") + std::string(c.mode);
  auto bad = start_client(feed.url, 2.5, "--bad " + modes);  // one process, one connection each
  const json outs = parse(bad->rest());
  ASSERT_EQ(outs.size(), std::size(kBadCases)) << outs.dump();
  for (std::size_t i = 0; i < std::size(kBadCases); ++i) {
    const BadCase& c = kBadCases[i];
    const json& out = outs[i];
    SCOPED_TRACE(c.mode);
    ASSERT_EQ(out["mode"], c.mode);
    bool status_seen = std::string(c.status).empty();
    for (const auto& s : out["statuses"]) {
      EXPECT_EQ(s["level"], 2) << s.dump();
      status_seen |= s["message"].get<std::string>().find(c.status) != std::string::npos;
    }
    EXPECT_TRUE(status_seen) << out.dump();
    if (c.dropped) {
      ASSERT_TRUE(out["closed"].is_object()) << out.dump();
      const int code = out["closed"]["code"];
      EXPECT_TRUE(code == 1008 || code == 1006) << code;
    } else if (std::string(c.error).empty()) {
      EXPECT_TRUE(out["closed"].is_null()) << out.dump();
    }
    if (*c.error) {
      EXPECT_EQ(out["error"], c.error);
    }
  }
  const json ok = parse(good->rest());
  expect_rate(ok["received"], kPose, "/stamp_ns");
  EXPECT_EQ(ok["closed"]["code"], 1001) << ok["closed"].dump();  // going away, not dropped
  const json summary = parse(feed.process->rest());
  EXPECT_EQ(summary["dropped"], 0);
  EXPECT_EQ(summary["live"]["dropped_misbehaving"], 2);  // errors, flood
  EXPECT_EQ(summary["live"]["refused"], 1);              // no-subprotocol
}

// A viewer that stops reading: at 1 kHz per channel and a 64 KiB backlog limit (the
// default 1 MiB takes minutes at 50 Hz), the server drops it as too slow, while a good client
// next to it keeps the full rate.
TEST_F(LiveView, StalledClientIsDroppedOthersUnaffected) {
  // 12 s: the kernel first absorbs up to its 4 MiB send buffer (tcp_wmem max) at ~0.3 MB/s.
  Feed feed = start_feed(12.0, 2, "--rate-hz 1000 --backlog-limit 65536");
  ASSERT_FALSE(feed.url.empty());
  const std::string port = feed.url.substr(feed.url.rfind(':') + 1);
  Process stall("python3 '" + (std::filesystem::path(TELEOP_LIVE_CLIENT).parent_path() / "stall_client.py").string() +
                "' " + port + " 14");
  auto good = start_client(feed.url, 30.0, std::string("--topics ") + kPose);
  const json summary = parse(feed.process->rest());
  EXPECT_EQ(summary["live"]["dropped_slow"], 1) << summary.dump();
  EXPECT_EQ(summary["dropped"], 0);
  const json ok = parse(good->rest());
  expect_rate(ok["received"], kPose, "/stamp_ns", 1000.0);
  int code = -1;
  stall.rest(&code);
  EXPECT_EQ(code, 0);
}

}  // namespace
