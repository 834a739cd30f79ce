#pragma once
// Factory of the cyclonedds backend. This header is vendor-neutral on purpose: every cyclonedds type
// stays inside the .cpp files of this folder.

#include <memory>

#include "transport/transport.hpp"

namespace teleop::transport {

std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantConfig& config);

}  // namespace teleop::transport
