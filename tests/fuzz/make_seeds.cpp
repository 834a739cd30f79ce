// Writes the seed corpora of the fuzz targets from the project's own writers, so the fuzzer
// starts from inputs that get past the first checks:
//   <out>/cdr_validate/        selector byte + payloads from log::cdr::encode
//   <out>/fastdds_deserialize/ selector byte + the same payloads (the wire layout is shared)
//   <out>/mcap_reader/         a small recording from log::Recorder, a torn copy, and a
//                              compact file of every message type from log::mcap::Writer
// The YAML corpora are copied from deploy/ by run_fuzz.sh.
//   usage: teleop_fuzz_make_seeds <out-dir>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "log/cdr.hpp"
#include "log/mcap_format.hpp"
#include "log/recorder.hpp"

namespace fs = std::filesystem;
using namespace teleop;

namespace {

using Bytes = std::vector<std::uint8_t>;

void write_file(const fs::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

template <class T>
Bytes encode(const T& sample) {
  std::array<std::uint8_t, 512> buffer{};
  const std::size_t n = log::cdr::encode(sample, buffer.data(), buffer.size());
  if (n == 0) throw std::runtime_error("sample does not fit the seed buffer");
  return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
}

msgs::SampleHeader header(std::uint64_t seq) { return {1, seq, static_cast<std::int64_t>(seq) * 1000000}; }

msgs::Reference reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = header(seq);
  r.p_WSref = {0.5, -0.2, 1.5};
  r.q_WSref = {0.9238795325112867, 0.0, 0.0, 0.3826834323650898};
  r.v_ref_Sref = {0.1, 0.0, -0.05};
  r.w_ref_Sref = {0.0, 0.02, 0.1};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 3;
  return r;
}
msgs::Feedback feedback(std::uint64_t seq) {
  msgs::Feedback f;
  f.header = header(seq);
  f.wrench_ext_S = {-5.0, 0.1, 0.2, 0.0, 0.01, -3.0};
  f.in_contact = true;
  f.echo_sequence = seq;
  f.echo_stamp_ns = 123456789;
  f.echo_held_ns = 250000;
  return f;
}
msgs::VehicleState vehicle_state(std::uint64_t seq) {
  msgs::VehicleState s;
  s.header = header(seq);
  s.p_WS = {0.5, -0.2, 1.5};
  s.v_W = {0.1, 0.0, 0.0};
  s.w_S = {0.0, 0.0, 0.1};
  s.wrench_ext_S = {-5.0, 0.0, 0.0, 0.0, 0.0, -3.0};
  s.mode = msgs::Mode::kTrack;
  s.anchor_id = 3;
  s.references_valid = seq;
  s.references_rejected = 2;
  return s;
}
msgs::Ping ping(std::uint64_t seq) {
  msgs::Ping p;
  p.header = header(seq);
  p.echo_sequence = seq - 1;
  p.echo_stamp_ns = 42;
  return p;
}

Bytes with_selector(std::uint8_t selector, const Bytes& payload) {
  Bytes out{selector};
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

// One valid sample and a few that each break one validation rule.
template <class T, class Make, class Bend>
void sample_seeds(const fs::path& cdr_dir, const fs::path& dds_dir, std::uint8_t type,
                  const char* name, Make make, Bend bend) {
  std::vector<T> samples{make(1)};
  for (int variant = 0; variant < 5; ++variant) {
    T s = make(2 + variant);
    bend(s, variant);
    samples.push_back(s);
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Bytes seed = with_selector(type, encode(samples[i]));
    const std::string file = std::string(name) + "_" + std::to_string(i);
    write_file(cdr_dir / file, seed);
    write_file(dds_dir / file, seed);
  }
  // Sequence mode: writers 0 and 1 interleaved, with a duplicate and an old sequence, then a
  // silence of 15 x 20 ms = 300 ms (record byte bits 3-7) after which writer 1 takes over.
  Bytes seq{static_cast<std::uint8_t>(type | 4u)};
  const std::pair<std::uint8_t, std::uint64_t> order[] = {{0, 1}, {1, 1}, {0, 2}, {0, 2}, {1, 5},
                                                          {1, 4}, {0, 3}, {15u << 3 | 1u, 6}, {0, 4}};
  for (const auto& [writer, n] : order) {
    seq.push_back(writer);
    const Bytes p = encode(make(n));
    seq.insert(seq.end(), p.begin(), p.end());
  }
  write_file(cdr_dir / (std::string(name) + "_sequence"), seq);
}

// A recording from the Recorder (one channel: each schema record carries the whole IDL, so
// fewer channels keep the seed, and every mutation of it, small), a torn copy of it, and a
// compact file of all four message types with empty schema texts, from the same writer.
void mcap_seeds(const fs::path& dir) {
  const fs::path path = dir / "recording.mcap";
  {
    log::RecorderOptions options;
    options.ring_capacity = 64;
    auto recorder = log::Recorder::open(path.string(), options);
    const auto ref = recorder->add_channel<msgs::Reference>("teleop/v1/reference", {{"vendor", "fastdds"}});
    for (std::uint64_t i = 1; i <= 3; ++i) {
      const auto t = static_cast<std::int64_t>(i) * 1000000;
      recorder->record(ref, reference(i), t, t - 10);
    }
    if (!recorder->close()) throw std::runtime_error("recorder failed: " + recorder->stats().failure);
  }
  std::ifstream in(path, std::ios::binary);
  const Bytes whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A crash mid-recording leaves a prefix: keep one that ends inside the summary.
  write_file(dir / "recording_torn.mcap", Bytes(whole.begin(), whole.end() - 120));

  log::mcap::Writer writer;
  writer.start("", "teleop fuzz seeds");
  auto channel = [&](std::uint16_t id, std::string_view schema, const char* topic) {
    writer.add_schema(id, schema, "omgidl", "");
    writer.add_channel(id, id, topic, "cdr", {});
  };
  channel(1, log::LogType<msgs::Reference>::kSchemaName, "reference");
  channel(2, log::LogType<msgs::Feedback>::kSchemaName, "feedback");
  channel(3, log::LogType<msgs::VehicleState>::kSchemaName, "vehicle_state");
  channel(4, log::LogType<msgs::Ping>::kSchemaName, "ping");
  auto message = [&](std::uint16_t id, std::uint64_t t, const Bytes& payload) {
    writer.add_message(id, 0, t, t, payload.data(), payload.size());
  };
  message(1, 10, encode(reference(1)));
  message(2, 11, encode(feedback(1)));
  message(3, 12, encode(vehicle_state(1)));
  message(4, 13, encode(ping(1)));
  writer.finish();
  write_file(dir / "compact.mcap", writer.pending());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <out-dir>\n", argv[0]);
    return 2;
  }
  try {
    const fs::path out = argv[1];
    const fs::path cdr = out / "cdr_validate", dds = out / "fastdds_deserialize", mcap = out / "mcap_reader";
    for (const auto& d : {cdr, dds, mcap}) fs::create_directories(d);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    sample_seeds<msgs::Reference>(cdr, dds, 0, "reference", reference, [&](msgs::Reference& r, int v) {
      if (v == 0) r.p_WSref[1] = nan;
      if (v == 1) r.v_ref_Sref[0] = 50.0;
      if (v == 2) r.q_WSref = {0.5, 0.5, 0.5, 0.0};
      if (v == 3) r.header.vehicle_id = 2;
      if (v == 4) r.passivity_energy_J = nan;
    });
    sample_seeds<msgs::Feedback>(cdr, dds, 1, "feedback", feedback, [&](msgs::Feedback& f, int v) {
      if (v == 0) f.wrench_ext_S[4] = nan;
      if (v == 1) f.wrench_ext_S[0] = -1e4;
      if (v == 2) f.wrench_ext_S[5] = 1e3;
      if (v == 3) f.in_contact = false;
      if (v == 4) f.passivity_energy_J = -nan;
    });
    sample_seeds<msgs::VehicleState>(cdr, dds, 2, "vehicle_state", vehicle_state,
                                     [&](msgs::VehicleState& s, int v) {
                                       if (v == 0) s.w_S[2] = std::numeric_limits<double>::infinity();
                                       if (v == 1) s.p_WS[0] = 2e3;
                                       if (v == 2) s.q_WS = {1.01, 0, 0, 0};
                                       if (v == 3) s.mode = static_cast<msgs::Mode>(7);
                                       if (v == 4) s.mode = msgs::Mode::kHold;
                                     });
    sample_seeds<msgs::Ping>(cdr, dds, 3, "ping", ping, [](msgs::Ping& p, int v) { p.echo_stamp_ns = -v; });
    mcap_seeds(mcap);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop_fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
