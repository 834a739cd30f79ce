<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS domain settings of the station in the two-machine setup of
     deploy/netns/two_hosts.sh: station at 10.77.0.2, vehicle at 10.77.0.1 (replace by your machines'
     addresses). The XML alternative to the neutral dds.peers / dds.interfaces keys; used by
     deploy/config/station_two_machines_xml.yaml as
       dds.cyclonedds_config: file://deploy/dds/cyclonedds_station_two_machines.xml
     Our backend applies it after its own generated settings, so what is here wins. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <!-- This host's interface towards the vehicle only. -->
      <Interfaces><NetworkInterface address="10.77.0.2"/></Interfaces>
      <!-- Unicast only: works where multicast does not (Wi-Fi, routed links, VPNs). -->
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="10.77.0.1"/></Peers>
      <LeaseDuration>10 s</LeaseDuration>
    </Discovery>
    <!-- SHM would bypass the network between two hosts on one box. -->
    <SharedMemory><Enable>false</Enable></SharedMemory>
  </Domain>
</CycloneDDS>
