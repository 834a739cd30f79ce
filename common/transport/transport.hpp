#pragma once
// Vendor-neutral publish/subscribe over plain message structs (msgs/messages.hpp).
//
//   auto participant = make_participant(config);              // throws on failure
//   auto pub = participant->create_publisher<msgs::Reference>("teleop/v1/reference", qos);
//   auto sub = participant->create_subscriber<msgs::Feedback>("teleop/v1/feedback", qos,
//                                                              on_event);
//   pub->publish(ref);                 // never throws; false if the vendor refused it
//   while (sub->take(fb, &info)) ...   // non-blocking
//
// Setup throws std::runtime_error naming what failed; the cyclic calls never throw.
// Backends (fastdds/, cyclonedds/, inproc/) are chosen at run time by ParticipantConfig::vendor
// and implement only the untyped RawWriter/RawReader below; no vendor type crosses this file.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "msgs/messages.hpp"
#include "transport/events.hpp"
#include "transport/participant_config.hpp"
#include "transport/peer_authentication.hpp"
#include "transport/qos.hpp"

namespace teleop::transport {

enum class MessageKind { kReference, kFeedback, kVehicleState, kPing };

template <class T>
constexpr MessageKind kind_of();
template <>
constexpr MessageKind kind_of<msgs::Reference>() { return MessageKind::kReference; }
template <>
constexpr MessageKind kind_of<msgs::Feedback>() { return MessageKind::kFeedback; }
template <>
constexpr MessageKind kind_of<msgs::VehicleState>() { return MessageKind::kVehicleState; }
template <>
constexpr MessageKind kind_of<msgs::Ping>() { return MessageKind::kPing; }

std::string to_string(MessageKind);

// Metadata of a taken sample.
struct SampleInfo {
  std::uint64_t writer_id = 0;        // stable per remote writer (hash of its GUID)
  std::int64_t source_stamp_ns = 0;   // DDS source timestamp (writer's system clock), 0 if none
  std::int64_t receive_stamp_ns = 0;  // this process's steady clock when taken [ns]
};

template <class T>
class Publisher {
 public:
  virtual ~Publisher() = default;
  // Never throws, never blocks longer than the reliable max_blocking_time.
  virtual bool publish(const T& sample) = 0;
  virtual std::int32_t matched_count() const = 0;
  virtual const std::string& topic() const = 0;
};

template <class T>
class Subscriber {
 public:
  virtual ~Subscriber() = default;
  // Takes the oldest available sample; false when none.
  virtual bool take(T& sample, SampleInfo* info = nullptr) = 0;
  // Blocks until data may be available or the timeout expires; true if data may be there.
  virtual bool wait(Nanos timeout) = 0;
  virtual std::int32_t matched_count() const = 0;
  virtual const std::string& topic() const = 0;
};

// --- backend side -------------------------------------------------------------------------

// Untyped entities a backend provides; `sample` points at the plain struct of `kind`.
class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual bool write(const void* sample) = 0;
  virtual std::int32_t matched_count() const = 0;
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual bool take(void* sample, SampleInfo* info) = 0;
  virtual std::int32_t matched_count() const = 0;
};

class Participant {
 public:
  virtual ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  virtual Vendor vendor() const = 0;

  // DDS Security: remote participants discovered and how their authentication went. Each
  // failure is also reported once, as it happens, to make_participant's handler (a
  // kPeerAuthenticationFailed event naming the peer; stderr without a handler). Fast DDS
  // only so far: Cyclone 0.10 exposes no authentication status, it returns zeros (and logs
  // its own handshake failures, e.g. "fsm: Begin handshake reply failed", to stderr).
  virtual PeerAuthentication peer_authentication() const { return {}; }

  template <class T>
  std::unique_ptr<Publisher<T>> create_publisher(const std::string& topic, const Qos& qos,
                                                 EventHandler on_event = {});
  template <class T>
  std::unique_ptr<Subscriber<T>> create_subscriber(const std::string& topic, const Qos& qos,
                                                   EventHandler on_event = {});

 protected:
  Participant() = default;
  // Each throws std::runtime_error naming the topic and what failed. The handler must be
  // installed at creation (Cyclone 0.10 may miss events on listeners set later).
  virtual std::unique_ptr<RawWriter> make_writer(MessageKind kind, const std::string& topic,
                                                 const Qos& qos, EventHandler on_event) = 0;
  virtual std::unique_ptr<RawReader> make_reader(MessageKind kind, const std::string& topic,
                                                 const Qos& qos, EventHandler on_event) = 0;
};

// Builds the participant of config.vendor. Throws std::runtime_error (or
// std::invalid_argument for a bad config) naming what failed. `on_event` gets the
// participant's own events (kPeerAuthenticationFailed), on a vendor or timer thread.
std::unique_ptr<Participant> make_participant(const ParticipantConfig& config,
                                              EventHandler on_event = {});

// Topic names are namespaced by vehicle id so several pairs share one domain.
// topic_name(7, "reference") == "teleop/v7/reference".
std::string topic_name(std::uint32_t vehicle_id, const std::string& stream);

// Throws std::invalid_argument with a message naming the policy if `qos` is not usable.
void validate(const Qos& qos);

}  // namespace teleop::transport

#include "transport/detail/typed_entities.hpp"
