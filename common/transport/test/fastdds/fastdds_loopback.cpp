#include "fastdds_loopback.hpp"

#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace teleop::transport::fastdds_test {

eprosima::fastdds::dds::DomainParticipantQos loopback_participant_qos(const std::string& name) {
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  eprosima::fastdds::dds::DomainParticipantQos q;
  q.name(name);
  auto& builtin = q.wire_protocol().builtin;
  builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
  builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(1, 500000000);

  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = 16;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports = {udp};

  Locator_t lo;
  lo.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(lo, 127, 0, 0, 1);
  lo.port = 0;
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(lo);
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(lo);
  q.wire_protocol().default_multicast_locator_list.clear();
  q.wire_protocol().default_unicast_locator_list.clear();
  q.wire_protocol().default_unicast_locator_list.push_back(lo);
  return q;
}

}  // namespace teleop::transport::fastdds_test
