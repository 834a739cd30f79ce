# Overlay: the vehicle's network set up by vendor XML instead of dds.peers / dds.interfaces.
#   teleop-vehicle --config deploy/config/vehicle.yaml --config deploy/config/vehicle_two_machines_xml.yaml
dds:
  loopback_only: false          # real network, set up by the XML below
  fastdds_profiles_file: deploy/dds/fastdds_two_machines.xml
  fastdds_participant_profile: vehicle
  cyclonedds_config: file://deploy/dds/cyclonedds_vehicle_two_machines.xml
