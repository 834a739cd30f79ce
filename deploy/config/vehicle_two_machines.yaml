# Overlay: the vehicle when the station is another machine on the network.
#   teleop-vehicle --config deploy/config/vehicle.yaml --config deploy/config/vehicle_two_machines.yaml
# Only what differs from vehicle.yaml: the network. The vehicle at 10.77.0.1, the station at
# 10.77.0.2 (the addresses deploy/netns/two_hosts.sh gives its two network namespaces).
dds:
  loopback_only: false          # real network: the addresses below
  peers: [10.77.0.2]            # unicast discovery: the station's address
  interfaces: [10.77.0.1]       # THIS machine's interface towards the station
