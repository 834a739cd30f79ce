#include "ready_file.hpp"

#include <time.h>

#include <cstdio>
#include <stdexcept>

#include "config/yaml_map.hpp"

namespace teleop::service {

namespace {
std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

std::string ReadyStatus::unmatched() const {
  std::string out;
  for (const auto& e : streams)
    if (e.matched < 1) out += (out.empty() ? "" : ", ") + e.stream + " (" + e.side + ")";
  return out;
}

void write_ready(const std::string& path, const ReadyStatus& s) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write the ready file '" + tmp + "'");
  std::fprintf(f, "up_ns: %lld\nall_matched: %s\nmatched_ns: %lld\nstreams:\n", static_cast<long long>(s.up_ns),
               s.all_matched ? "true" : "false", static_cast<long long>(s.matched_ns));
  for (const auto& e : s.streams)
    std::fprintf(f, "  - {stream: \"%s\", side: %s, matched: %d}\n", e.stream.c_str(), e.side.c_str(), e.matched);
  const bool ok = std::fclose(f) == 0;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write the ready file '" + path + "'");
}

ReadyStatus read_ready(const std::string& path) {
  const auto root = config::Map::load_file(path);
  ReadyStatus s;
  s.up_ns = root.required<std::int64_t>("up_ns");
  s.all_matched = root.required<bool>("all_matched");
  s.matched_ns = root.required<std::int64_t>("matched_ns");
  for (const auto& m : root.list("streams")) {
    s.streams.push_back({m.required<std::string>("stream"), m.required<std::string>("side"),
                         m.required<int>("matched")});
    m.finish();
  }
  root.finish();
  return s;
}

ReadyFile::ReadyFile(std::string path, std::function<std::vector<StreamEnd>()> ends)
    : path_(std::move(path)), ends_(std::move(ends)) {
  status_.up_ns = monotonic_ns();
}

void ReadyFile::update() {
  std::vector<StreamEnd> now = ends_();
  bool changed = !written_ || now.size() != status_.streams.size();
  for (std::size_t i = 0; !changed && i < now.size(); ++i) changed = now[i].matched != status_.streams[i].matched;
  if (!changed) return;
  status_.streams = std::move(now);
  bool all = true;
  for (const auto& e : status_.streams) all = all && e.matched >= 1;
  if (all && !status_.all_matched) status_.matched_ns = monotonic_ns();
  status_.all_matched = all;
  write_ready(path_, status_);
  written_ = true;
}

}  // namespace teleop::service
