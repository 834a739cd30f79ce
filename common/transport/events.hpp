#pragma once
// One event interface for every backend. Handlers run on a vendor thread: keep them short,
// never block, never throw.

#include <cstdint>
#include <functional>
#include <string>

namespace teleop::transport {

enum class EventKind {
  kDataAvailable,        // reader: at least one sample can be taken
  kDeadlineMissed,       // reader: no sample within the deadline; writer: none written
  kLivelinessChanged,    // reader: a matched writer became alive / not alive
  kLivelinessLost,       // writer: failed to assert liveliness within its lease
  kPublicationMatched,   // writer: matched reader count changed
  kSubscriptionMatched,  // reader: matched writer count changed
  kIncompatibleQos,      // requested (reader) or offered (writer) QoS incompatible with a peer
  kSampleLost,           // reader: samples lost in the network (best effort gaps, etc.)
  kSampleRejected,       // reader: a sample could not be accepted (malformed, resource limits)
  kPeerAuthenticationFailed,  // participant: a discovered peer was refused or did not
                              // authenticate in time (DDS Security); detail names the peer
};

std::string to_string(EventKind);

struct Event {
  EventKind kind = EventKind::kDataAvailable;
  std::string topic;  // "" for participant events
  // total count of this event on the entity, and the change since the previous callback.
  std::int32_t total_count = 0;
  std::int32_t total_count_change = 0;
  // Matched: current matched count. Liveliness: alive writer count.
  std::int32_t current_count = 0;
  // Free text from the backend, e.g. the offending QoS policy.
  std::string detail;
};

using EventHandler = std::function<void(const Event&)>;

}  // namespace teleop::transport
