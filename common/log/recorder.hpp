#pragma once
// Crash-safe session recording in MCAP. The 1 kHz thread calls record(), which encodes the
// sample (CDR) straight into a slot of a preallocated single-producer/single-consumer ring
// and returns: no lock, no allocation, no system call. A writer thread drains the ring into
// the open MCAP chunk; at least every flush interval (or when the chunk reaches chunk_size)
// it closes the chunk -- compresses it, appends its message indexes -- and write()s it, so a
// SIGKILL loses at most the open chunk and leaves a valid prefix of complete chunks (see
// Reader / recover()). An optional MessageSink (the live view) sees the same channels and
// samples, from the writer thread. A clean close() appends DataEnd, the summary (schemas,
// channels, statistics, chunk indexes) and the footer, so a viewer seeks by time without
// scanning the file. A write error (disk full, I/O error) stops recording, never the
// caller: record() keeps returning quickly and stats().failed says why.
//
// Threads: setup (open, add_channel, close) from any one thread; record() from ONE producer
// thread at a time (it is the ring's single producer). Several real-time threads that must
// record each open their own Recorder (their own file); this keeps record() wait-free.

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "log/cdr.hpp"
#include "log/mcap_format.hpp"
#include "log/message_sink.hpp"

namespace teleop::log {

struct RecorderOptions {
  // Close the open chunk and write() it at least this often; must be in (0, 100] ms: it
  // bounds what a crash loses.
  std::chrono::milliseconds flush_interval{50};
  // Chunk compression, done on the writer thread (choice measured in docs/logging.md).
  mcap::Compression compression = mcap::Compression::kZstd;
  // A chunk is also closed when its uncompressed records reach this many bytes (bounds the
  // writer's memory and the loss at rates far above ours); in [4 KiB, 64 MiB].
  std::size_t chunk_size = mcap::Writer::kDefaultChunkSize;
  // fdatasync() this often so a power loss also loses little; 0 = never.
  std::chrono::milliseconds fsync_interval{1000};
  // Ring slots (rounded up to a power of two); each holds one encoded sample.
  std::size_t ring_capacity = 8192;
  // Also handed every channel and sample, from the writer thread (not owned; must outlive
  // the Recorder). It keeps receiving samples after a write failure.
  MessageSink* sink = nullptr;
};

struct RecorderStats {
  std::uint64_t recorded = 0;  // samples accepted by record()
  std::uint64_t dropped = 0;   // samples refused because the ring was full
  std::uint64_t refused_after_failure = 0;  // samples refused because recording had failed
  std::uint64_t flushed = 0;   // samples whose chunk reached the kernel (write() returned)
  std::uint64_t bytes_flushed = 0;
  bool failed = false;
  std::string failure;  // why recording stopped, e.g. "write to 'x.mcap' failed: No space..."
};

// A channel of messages of type T; returned by add_channel<T>, passed to record().
template <class T>
struct ChannelId {
  std::uint16_t id = 0;
};

class Recorder {
 public:
  // Largest encoded sample a ring slot holds: a full foxglove::SceneUpdate (one entity with
  // an arrow, a cube, a sphere and a cylinder: 596 B) is the largest type; VehicleState is 276 B.
  static constexpr std::size_t kSlotPayload = 640;

  // Creates/truncates `path`, writes the MCAP header and starts the writer thread.
  // Throws std::runtime_error naming the path and the errno text if it cannot be opened,
  // std::invalid_argument naming the option if `options` is out of range.
  static std::unique_ptr<Recorder> open(const std::string& path, RecorderOptions options = {});

  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Setup time only (allocates). One schema per type (omgidl, the IDL text), one channel per
  // topic (cdr). Throws std::invalid_argument on a duplicate topic or too many channels.
  template <class T>
  ChannelId<T> add_channel(const std::string& topic, const mcap::Metadata& metadata = {}) {
    static_assert(sizeof(LogType<T>) > 0, "not a recordable type (see log/fields.hpp)");
    const std::uint16_t id = register_channel(topic, LogType<T>::kSchemaName,
                                              idl_text(LogType<T>::kIdl), metadata,
                                              cdr::encoded_size<T>());
    return ChannelId<T>{id};
  }

  // Real-time safe: never blocks, never allocates. Returns false (and counts it) if the ring
  // is full or recording has failed. Times are ns on the caller's clock (steady clock).
  template <class T>
  bool record(ChannelId<T> channel, const T& sample, std::int64_t log_time_ns,
              std::int64_t publish_time_ns) noexcept {
    if (failed_.load(std::memory_order_relaxed) || closing_.load(std::memory_order_relaxed)) {
      bump(refused_after_failure_);
      return false;
    }
    Slot* slot = try_claim();
    if (!slot) {
      bump(dropped_);
      return false;
    }
    const std::size_t size = cdr::encode(sample, slot->data.data(), slot->data.size());
    slot->channel = channel.id;
    slot->size = static_cast<std::uint16_t>(size);
    slot->log_time_ns = log_time_ns;
    slot->publish_time_ns = publish_time_ns;
    publish();
    bump(recorded_);
    return true;
  }

  // Snapshot of the counters (allocates for `failure`: not for the real-time thread).
  RecorderStats stats() const;
  // Real-time safe subset.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }

  // Drains the ring, writes the summary and footer, syncs and closes. Idempotent; the
  // destructor calls it. Returns false if recording had failed (see stats().failure).
  bool close();

  const std::string& path() const noexcept { return path_; }

 private:
  struct Slot {
    std::uint16_t channel = 0;
    std::uint16_t size = 0;
    std::int64_t log_time_ns = 0;
    std::int64_t publish_time_ns = 0;
    std::array<std::uint8_t, kSlotPayload> data{};
  };
  struct PendingChannel {
    std::uint16_t id, schema_id;
    bool new_schema;
    std::string topic, schema_name;
    std::string_view schema_text;
    mcap::Metadata metadata;
  };

  Recorder(std::string path, int fd, RecorderOptions options);

  std::uint16_t register_channel(const std::string& topic, std::string_view schema_name,
                                 std::string_view schema_text, const mcap::Metadata& metadata,
                                 std::size_t encoded_size);
  void run();
  void write_channels(const std::vector<PendingChannel>& channels, bool ok);
  std::uint64_t drain_ring(std::uint64_t head, bool ok);
  bool write_pending();
  void fail(const std::string& why);

  // Producer side of the ring.
  Slot* try_claim() noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ >= slots_.size()) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= slots_.size()) return nullptr;
    }
    return &slots_[head & mask_];
  }
  void publish() noexcept {
    head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  // Counters written only by the producer: a plain load+store is enough and cheaper.
  static void bump(std::atomic<std::uint64_t>& counter) noexcept {
    counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  const std::string path_;
  int fd_;
  const RecorderOptions options_;
  std::vector<Slot> slots_;
  std::uint64_t mask_;

  alignas(64) std::atomic<std::uint64_t> head_{0};
  std::uint64_t cached_tail_ = 0;  // producer's view of tail_
  std::atomic<std::uint64_t> recorded_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> refused_after_failure_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> flushed_{0};
  std::atomic<std::uint64_t> bytes_flushed_{0};
  std::atomic<bool> failed_{false};
  std::atomic<bool> closing_{false};
  std::atomic<bool> stop_{false};
  alignas(64) mutable std::mutex setup_mutex_;  // channels/topics and failure_
  std::vector<PendingChannel> pending_channels_;
  std::vector<std::string> topics_;
  std::vector<std::string> schema_names_;  // index = schema id - 1
  std::string failure_;
  bool closed_ = false;

  mcap::Writer writer_;  // writer thread only (after open)
  std::thread thread_;
};

}  // namespace teleop::log
