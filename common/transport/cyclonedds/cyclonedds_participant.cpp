#include "transport/cyclonedds/cyclonedds_participant.hpp"

#include <stdexcept>

namespace teleop::transport {

std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantConfig&) {
  throw std::runtime_error("cyclonedds backend: not implemented yet");
}

}  // namespace teleop::transport
