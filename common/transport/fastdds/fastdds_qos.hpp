#pragma once
// Fast DDS QoS of one participant and of its writers and readers, from the neutral
// ParticipantConfig and Qos (as cyclonedds_xml.hpp does for Cyclone). Only this folder uses it.

#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "transport/transport.hpp"

namespace teleop::transport::fastdds {

// Every neutral policy applied explicitly; shared_memory: data sharing on (automatic) or off.
eprosima::fastdds::dds::DataWriterQos writer_qos(eprosima::fastdds::dds::Publisher* pub, const Qos& qos,
                                                 bool shared_memory);
eprosima::fastdds::dds::DataReaderQos reader_qos(eprosima::fastdds::dds::Subscriber* sub, const Qos& qos,
                                                 bool shared_memory);
std::string describe(const Qos& q);  // for error messages

// Discovery, transports (UDP with optional wire loss, shared memory), peers and locators.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const ParticipantConfig& c);
// DDS Security: the builtin plugins' properties (nothing when security is off).
void add_security(eprosima::fastdds::dds::DomainParticipantQos& q, const SecurityConfig& s);
// The participant index to use (-1: Fast DDS chooses); throws when the slots are exhausted.
std::int32_t participant_index(const ParticipantConfig& c);
// Intraprocess delivery, a process-wide setting (the last participant created decides).
void set_intraprocess(bool on);
// Appended to participant-creation errors.
std::string security_hint(const ParticipantConfig& c);

}  // namespace teleop::transport::fastdds
