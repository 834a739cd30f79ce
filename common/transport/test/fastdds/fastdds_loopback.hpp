#pragma once
// Loopback participant QoS for the programs that talk to Fast DDS directly (rogue writer, raw
// ping-pong). Mirrors the backend's loopback_only profile: builtin transports off, one UDPv4
// transport whitelisted to 127.0.0.1, unicast-only locators, initial peers 127.0.0.1, no SHM.

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace teleop::transport::fastdds_test {

eprosima::fastdds::dds::DomainParticipantQos loopback_participant_qos(const std::string& name);

}  // namespace teleop::transport::fastdds_test
