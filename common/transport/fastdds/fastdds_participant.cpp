#include "transport/fastdds/fastdds_participant.hpp"

#include <stdexcept>

namespace teleop::transport {

std::unique_ptr<Participant> make_fastdds_participant(const ParticipantConfig&) {
  throw std::runtime_error("fastdds backend: not implemented yet");
}

}  // namespace teleop::transport
