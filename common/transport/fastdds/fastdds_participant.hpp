#pragma once
// Factory of the fastdds backend. This header is vendor-neutral on purpose: every fastdds type
// stays inside the .cpp files of this folder.

#include <memory>

#include "transport/transport.hpp"

namespace teleop::transport {

std::unique_ptr<Participant> make_fastdds_participant(const ParticipantConfig& config,
                                                      EventHandler on_event);

}  // namespace teleop::transport
