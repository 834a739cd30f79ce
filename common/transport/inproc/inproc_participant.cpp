#include "transport/inproc/inproc_participant.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <variant>
#include <vector>

namespace teleop::transport {
namespace {

using AnySample = std::variant<msgs::Reference, msgs::Feedback, msgs::VehicleState, msgs::Ping>;

AnySample copy_in(MessageKind kind, const void* p) {
  switch (kind) {
    case MessageKind::kReference: return *static_cast<const msgs::Reference*>(p);
    case MessageKind::kFeedback: return *static_cast<const msgs::Feedback*>(p);
    case MessageKind::kVehicleState: return *static_cast<const msgs::VehicleState*>(p);
    case MessageKind::kPing: return *static_cast<const msgs::Ping*>(p);
  }
  throw std::logic_error("inproc: unknown message kind");
}

void copy_out(const AnySample& s, void* p) {
  std::visit([p](const auto& m) { *static_cast<std::decay_t<decltype(m)>*>(p) = m; }, s);
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Endpoint {
  MessageKind kind;
  std::string topic;
  Qos qos;
  EventHandler on_event;
  std::uint64_t id;
};

struct Stored {
  AnySample sample;
  std::uint64_t writer_id;
};

struct ReaderState : Endpoint {
  std::deque<Stored> queue;  // guarded by Domain::mutex
  std::int32_t matched = 0;
};

struct WriterState : Endpoint {
  std::deque<AnySample> history;  // TRANSIENT_LOCAL only
  std::int32_t matched = 0;
};

bool compatible(const Qos& writer, const Qos& reader) {
  if (reader.reliability == Reliability::kReliable &&
      writer.reliability == Reliability::kBestEffort)
    return false;
  if (reader.durability == Durability::kTransientLocal &&
      writer.durability == Durability::kVolatile)
    return false;
  return true;
}

void push_bounded(std::deque<Stored>& q, Stored s, const Qos& qos) {
  q.push_back(std::move(s));
  if (qos.history == HistoryKind::kKeepLast) {
    while (q.size() > static_cast<std::size_t>(qos.depth)) q.pop_front();
  }
}

// One per domain id; shared by every participant of that domain in this process.
class Domain {
 public:
  static std::shared_ptr<Domain> get(std::uint32_t domain_id) {
    static std::mutex registry_mutex;
    static std::map<std::uint32_t, std::weak_ptr<Domain>> registry;
    std::lock_guard<std::mutex> lock(registry_mutex);
    auto& weak = registry[domain_id];
    auto domain = weak.lock();
    if (!domain) {
      domain = std::make_shared<Domain>();
      weak = domain;
    }
    return domain;
  }

  std::mutex mutex;
  std::vector<WriterState*> writers;
  std::vector<ReaderState*> readers;
  std::uint64_t next_id = 1;
};

// Events are collected under the lock and delivered after it is released, so a handler may
// call back into the transport.
using Pending = std::vector<std::pair<EventHandler, Event>>;

void deliver(Pending& pending) {
  for (auto& [handler, event] : pending)
    if (handler) handler(event);
}

void match(WriterState& w, ReaderState& r, int delta, Pending& out) {
  if (w.topic != r.topic) return;
  if (w.kind != r.kind) {
    return;  // different type on the same topic: never matches (DDS would report inconsistent topic)
  }
  if (!compatible(w.qos, r.qos)) {
    if (delta > 0) {
      Event e{EventKind::kIncompatibleQos, w.topic, 1, 1, 0, "reliability or durability"};
      out.emplace_back(w.on_event, e);
      out.emplace_back(r.on_event, e);
    }
    return;
  }
  w.matched += delta;
  r.matched += delta;
  out.emplace_back(w.on_event,
                   Event{EventKind::kPublicationMatched, w.topic, 0, delta, w.matched, ""});
  out.emplace_back(r.on_event,
                   Event{EventKind::kSubscriptionMatched, r.topic, 0, delta, r.matched, ""});
  if (delta > 0 && r.qos.durability == Durability::kTransientLocal && !w.history.empty()) {
    for (const auto& s : w.history) push_bounded(r.queue, Stored{s, w.id}, r.qos);
    out.emplace_back(r.on_event, Event{EventKind::kDataAvailable, r.topic, 0, 0, 0, ""});
  }
}

class InProcWriter final : public RawWriter {
 public:
  InProcWriter(std::shared_ptr<Domain> domain, MessageKind kind, const std::string& topic,
               const Qos& qos, EventHandler on_event)
      : domain_(std::move(domain)) {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(domain_->mutex);
      state_.kind = kind;
      state_.topic = topic;
      state_.qos = qos;
      state_.on_event = std::move(on_event);
      state_.id = domain_->next_id++;
      domain_->writers.push_back(&state_);
      for (auto* r : domain_->readers) match(state_, *r, +1, pending);
    }
    deliver(pending);
  }
  ~InProcWriter() override {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(domain_->mutex);
      auto& ws = domain_->writers;
      ws.erase(std::remove(ws.begin(), ws.end(), &state_), ws.end());
      for (auto* r : domain_->readers) match(state_, *r, -1, pending);
    }
    // Only the peers hear about it: this writer's own handler must not run any more.
    for (auto& [handler, event] : pending)
      if (event.kind == EventKind::kSubscriptionMatched && handler) handler(event);
  }

  bool write(const void* sample) override {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(domain_->mutex);
      AnySample s = copy_in(state_.kind, sample);
      if (state_.qos.durability == Durability::kTransientLocal) {
        state_.history.push_back(s);
        const std::size_t keep =
            state_.qos.history == HistoryKind::kKeepLast ? state_.qos.depth : 1000000;
        while (state_.history.size() > keep) state_.history.pop_front();
      }
      for (auto* r : domain_->readers) {
        if (r->topic != state_.topic || r->kind != state_.kind) continue;
        if (!compatible(state_.qos, r->qos)) continue;
        push_bounded(r->queue, Stored{s, state_.id}, r->qos);
        pending.emplace_back(r->on_event,
                             Event{EventKind::kDataAvailable, r->topic, 0, 0, 0, ""});
      }
    }
    deliver(pending);
    return true;
  }

  std::int32_t matched_count() const override {
    std::lock_guard<std::mutex> lock(domain_->mutex);
    return state_.matched;
  }

 private:
  std::shared_ptr<Domain> domain_;
  WriterState state_;
};

class InProcReader final : public RawReader {
 public:
  InProcReader(std::shared_ptr<Domain> domain, MessageKind kind, const std::string& topic,
               const Qos& qos, EventHandler on_event)
      : domain_(std::move(domain)) {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(domain_->mutex);
      state_.kind = kind;
      state_.topic = topic;
      state_.qos = qos;
      state_.on_event = std::move(on_event);
      state_.id = domain_->next_id++;
      domain_->readers.push_back(&state_);
      for (auto* w : domain_->writers) match(*w, state_, +1, pending);
    }
    deliver(pending);
  }
  ~InProcReader() override {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(domain_->mutex);
      auto& rs = domain_->readers;
      rs.erase(std::remove(rs.begin(), rs.end(), &state_), rs.end());
      for (auto* w : domain_->writers) match(*w, state_, -1, pending);
    }
    // Only the peers hear about it: this reader's own handler must not run any more.
    for (auto& [handler, event] : pending)
      if (event.kind == EventKind::kPublicationMatched && handler) handler(event);
  }

  bool take(void* sample, SampleInfo* info) override {
    std::lock_guard<std::mutex> lock(domain_->mutex);
    if (state_.queue.empty()) return false;
    copy_out(state_.queue.front().sample, sample);
    if (info) {
      info->writer_id = state_.queue.front().writer_id;
      info->source_stamp_ns = 0;
      info->receive_stamp_ns = steady_ns();
    }
    state_.queue.pop_front();
    return true;
  }

  std::int32_t matched_count() const override {
    std::lock_guard<std::mutex> lock(domain_->mutex);
    return state_.matched;
  }

 private:
  std::shared_ptr<Domain> domain_;
  ReaderState state_;
};

class InProcParticipant final : public Participant {
 public:
  explicit InProcParticipant(std::uint32_t domain_id) : domain_(Domain::get(domain_id)) {}
  Vendor vendor() const override { return Vendor::kInProc; }

 protected:
  std::unique_ptr<RawWriter> make_writer(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    return std::make_unique<InProcWriter>(domain_, kind, topic, qos, std::move(on_event));
  }
  std::unique_ptr<RawReader> make_reader(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    return std::make_unique<InProcReader>(domain_, kind, topic, qos, std::move(on_event));
  }

 private:
  std::shared_ptr<Domain> domain_;
};

}  // namespace

std::unique_ptr<Participant> make_inproc_participant(const ParticipantConfig& config) {
  return std::make_unique<InProcParticipant>(config.domain_id);
}

}  // namespace teleop::transport
