#pragma once
// In-process backend: no network, synchronous delivery in the writer's thread. For unit tests
// and the lockstep runner, never a substitute for a vendor in integration tests.
//
// Participants with the same domain id in one process see each other. Honoured: topic and
// type matching, reliability compatibility (a reliable reader never matches a best-effort
// writer; both get kIncompatibleQos), KEEP_LAST depth, KEEP_ALL, TRANSIENT_LOCAL history
// for late joiners, matched events. Not modelled: deadline, lifespan, liveliness (there is
// no time here that is not the caller's).

#include <memory>

#include "transport/transport.hpp"

namespace teleop::transport {

std::unique_ptr<Participant> make_inproc_participant(const ParticipantConfig& config);

}  // namespace teleop::transport
