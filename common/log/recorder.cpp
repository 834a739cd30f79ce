#include "log/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "log/format.hpp"

namespace teleop::log {

namespace {

constexpr std::string_view kLibrary = "teleop_log 0.1";
// Smaller chunks compress poorly and multiply the index records; larger ones are memory no
// recording of ours needs (the reader refuses records over 256 MiB).
constexpr std::size_t kMinChunkSize = 4 * 1024, kMaxChunkSize = 64 << 20;
constexpr std::size_t kMaxChannels = 1024;

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 2;
  while (p < n) p <<= 1;
  return p;
}

}  // namespace

std::unique_ptr<Recorder> Recorder::open(const std::string& path, RecorderOptions options) {
  using std::chrono::milliseconds;
  if (options.flush_interval <= milliseconds(0) || options.flush_interval > milliseconds(100)) {
    throw std::invalid_argument("recorder: 'flush_interval' = " +
                                std::to_string(options.flush_interval.count()) +
                                " ms must be in (0, 100] ms");
  }
  if (options.fsync_interval < milliseconds(0)) {
    throw std::invalid_argument("recorder: 'fsync_interval' = " +
                                std::to_string(options.fsync_interval.count()) +
                                " ms must be >= 0 (0 = never)");
  }
  if (options.ring_capacity < 2 || options.ring_capacity > (std::size_t{1} << 24)) {
    throw std::invalid_argument("recorder: 'ring_capacity' = " +
                                std::to_string(options.ring_capacity) +
                                " must be in [2, 16777216] slots");
  }
  if (options.chunk_size < kMinChunkSize || options.chunk_size > kMaxChunkSize) {
    throw std::invalid_argument("recorder: 'chunk_size' = " + std::to_string(options.chunk_size) +
                                " must be in [4096, 67108864] bytes");
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error("recorder: cannot open '" + path + "' for writing: " +
                             std::strerror(err));
  }
  return std::unique_ptr<Recorder>(new Recorder(path, fd, options));
}

Recorder::Recorder(std::string path, int fd, RecorderOptions options)
    : path_(std::move(path)),
      fd_(fd),
      options_(options),
      writer_(options.compression, options.chunk_size) {
  slots_.resize(round_up_pow2(options_.ring_capacity));
  mask_ = slots_.size() - 1;
  writer_.start("", kLibrary);
  writer_.add_metadata(format::kMetadataName,
                       {{std::string(format::kVersionKey), std::to_string(format::kVersion)}});
  thread_ = std::thread([this] { run(); });
}

Recorder::~Recorder() { close(); }

std::uint16_t Recorder::register_channel(const std::string& topic, std::string_view schema_name,
                                         std::string_view schema_text,
                                         const mcap::Metadata& metadata,
                                         std::size_t encoded_size) {
  if (encoded_size == 0 || encoded_size > kSlotPayload) {
    throw std::invalid_argument("recorder: type '" + std::string(schema_name) + "' encodes to " +
                                std::to_string(encoded_size) + " bytes, more than a ring slot (" +
                                std::to_string(kSlotPayload) + ")");
  }
  std::lock_guard<std::mutex> lock(setup_mutex_);
  if (closed_) throw std::logic_error("recorder: add_channel('" + topic + "') after close()");
  for (const auto& t : topics_) {
    if (t == topic) throw std::invalid_argument("recorder: duplicate channel topic '" + topic + "'");
  }
  if (topics_.size() >= kMaxChannels) {
    throw std::invalid_argument("recorder: more than " + std::to_string(kMaxChannels) + " channels");
  }
  std::uint16_t schema_id = 0;
  for (std::size_t i = 0; i < schema_names_.size(); ++i) {
    if (schema_names_[i] == schema_name) schema_id = static_cast<std::uint16_t>(i + 1);
  }
  const bool new_schema = schema_id == 0;
  if (new_schema) {
    schema_names_.emplace_back(schema_name);
    schema_id = static_cast<std::uint16_t>(schema_names_.size());
  }
  topics_.push_back(topic);
  const auto id = static_cast<std::uint16_t>(topics_.size());
  pending_channels_.push_back(
      {id, schema_id, new_schema, topic, std::string(schema_name), schema_text, metadata});
  return id;
}

void Recorder::fail(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(setup_mutex_);
    if (failure_.empty()) failure_ = why;
  }
  failed_.store(true, std::memory_order_release);
}

bool Recorder::write_pending() {
  const auto& bytes = writer_.pending();
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      fail("write to '" + path_ + "' failed: " + std::strerror(err));
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  bytes_flushed_.fetch_add(bytes.size(), std::memory_order_relaxed);
  writer_.consume_pending();
  return true;
}

// New channels (and their schemas) to the sink and, unless writing failed, to the file.
void Recorder::write_channels(const std::vector<PendingChannel>& channels, bool ok) {
  for (const auto& c : channels) {
    if (options_.sink) {
      options_.sink->on_channel({c.id, c.topic, c.schema_name, c.schema_text, "cdr", c.metadata});
    }
    if (!ok) continue;
    if (c.new_schema) writer_.add_schema(c.schema_id, c.schema_name, "omgidl", c.schema_text);
    writer_.add_channel(c.id, c.schema_id, c.topic, "cdr", c.metadata);
  }
}

// The ring's samples up to `head` to the sink and, unless writing failed, to the writer.
// Returns the new tail (= head).
std::uint64_t Recorder::drain_ring(std::uint64_t head, bool ok) {
  std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  for (; tail != head; ++tail) {
    const Slot& slot = slots_[tail & mask_];
    if (options_.sink) {
      options_.sink->on_message(slot.channel, slot.log_time_ns, slot.data.data(), slot.size);
    }
    if (!ok) continue;  // after a failure the ring is only emptied (and the sink fed)
    writer_.add_message(slot.channel, 0, static_cast<std::uint64_t>(slot.log_time_ns),
                        static_cast<std::uint64_t>(slot.publish_time_ns), slot.data.data(),
                        slot.size);
  }
  tail_.store(tail, std::memory_order_release);
  return tail;
}

void Recorder::run() {
  using Clock = std::chrono::steady_clock;
  // Waking twice per flush interval keeps the flush deadline while costing few wake-ups;
  // the ring (8192 slots by default) holds 400 ms of 20 channels at 1 kHz, far more.
  const auto poll = std::max<std::chrono::milliseconds>(options_.flush_interval / 2,
                                                        std::chrono::milliseconds(1));
  auto last_close = Clock::now();
  auto last_sync = last_close;
  std::vector<PendingChannel> channels;
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    // Snapshot the head before taking the channel list: every sample below the snapshot was
    // published after its channel was registered, so its Channel record is written first.
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    {
      std::lock_guard<std::mutex> lock(setup_mutex_);
      channels.swap(pending_channels_);
    }
    const bool ok = !failed_.load(std::memory_order_relaxed);
    write_channels(channels, ok);
    channels.clear();
    const std::uint64_t tail = drain_ring(head, ok);

    const auto now = Clock::now();
    if (ok && (stopping || now - last_close >= options_.flush_interval)) {
      writer_.close_chunk();
      last_close = now;
    }
    // pending() holds the chunks closed (by the deadline above or by size while draining)
    // and new Schema/Channel records.
    if (!failed_.load(std::memory_order_relaxed) && !writer_.pending().empty() &&
        write_pending()) {
      flushed_.store(writer_.message_count() - writer_.open_chunk_messages(),
                     std::memory_order_release);
    }
    if (ok && options_.fsync_interval.count() > 0 && now - last_sync >= options_.fsync_interval) {
      ::fdatasync(fd_);
      last_sync = now;
    }
    if (stopping && head_.load(std::memory_order_acquire) == tail) break;
    if (!stopping) std::this_thread::sleep_for(poll);
  }
  if (!failed_.load(std::memory_order_relaxed)) {
    writer_.finish();
    write_pending();
    if (options_.fsync_interval.count() > 0) ::fdatasync(fd_);
  }
}

RecorderStats Recorder::stats() const {
  RecorderStats s;
  s.recorded = recorded_.load(std::memory_order_relaxed);
  s.dropped = dropped_.load(std::memory_order_relaxed);
  s.refused_after_failure = refused_after_failure_.load(std::memory_order_relaxed);
  s.flushed = flushed_.load(std::memory_order_acquire);
  s.bytes_flushed = bytes_flushed_.load(std::memory_order_relaxed);
  s.failed = failed_.load(std::memory_order_acquire);
  if (s.failed) {
    std::lock_guard<std::mutex> lock(setup_mutex_);
    s.failure = failure_;
  }
  return s;
}

bool Recorder::close() {
  {
    std::lock_guard<std::mutex> lock(setup_mutex_);
    if (closed_) return !failed_.load();
    closed_ = true;
  }
  closing_.store(true, std::memory_order_relaxed);
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (::close(fd_) != 0 && !failed_.load()) {
    const int err = errno;
    fail("close of '" + path_ + "' failed: " + std::strerror(err));
  }
  fd_ = -1;
  return !failed_.load();
}

}  // namespace teleop::log
