# Overlay: the station's network set up by vendor XML instead of dds.peers / dds.interfaces.
#   teleop-station --config deploy/config/station.yaml --config deploy/config/station_two_machines_xml.yaml
dds:
  loopback_only: false          # real network, set up by the XML below
  fastdds_profiles_file: deploy/dds/fastdds_two_machines.xml
  fastdds_participant_profile: station
  cyclonedds_config: file://deploy/dds/cyclonedds_station_two_machines.xml
