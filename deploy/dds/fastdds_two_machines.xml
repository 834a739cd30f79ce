<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS participant profiles for the two-machine setup of deploy/netns/two_hosts.sh:
     vehicle at 10.77.0.1, station at 10.77.0.2 (replace by your machines' addresses).
     The XML alternative to the neutral dds.peers / dds.interfaces keys, for settings those
     do not cover. Used by deploy/config/*_two_machines_xml.yaml:
       dds.fastdds_profiles_file: deploy/dds/fastdds_two_machines.xml
       dds.fastdds_participant_profile: station | vehicle
     Entity QoS (reliability, history, deadline, ...) still comes from the service config. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDP only (no SHM: it would bypass the network between two hosts on one box),
           bound to this host's address; 16 participant indices per initial peer. -->
      <transport_descriptor>
        <transport_id>udp_station</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList><address>10.77.0.2</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_vehicle</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList><address>10.77.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="station">
      <rtps>
        <name>station</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>udp_station</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <!-- Our watchdogs (~100 ms) guard safety; the lease only cleans up. -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <!-- Unicast discovery: the vehicle. -->
          <initialPeersList>
            <locator><udpv4><address>10.77.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="vehicle">
      <rtps>
        <name>vehicle</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>udp_vehicle</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>10.77.0.2</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
