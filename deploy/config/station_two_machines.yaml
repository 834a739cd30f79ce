# Overlay: the station when the vehicle is another machine on the network.
#   teleop-station --config deploy/config/station.yaml --config deploy/config/station_two_machines.yaml
# Only what differs from station.yaml: the network. The station at 10.77.0.2, the vehicle at
# 10.77.0.1 (the addresses deploy/netns/two_hosts.sh gives its two network namespaces). On
# real machines, put their addresses here; nothing else changes.
dds:
  loopback_only: false          # real network: the addresses below
  # Unicast discovery: the vehicle's address. Multicast discovery (peers: []) also works on a
  # LAN whose switch forwards multicast; unicast peers also work across routed networks.
  peers: [10.77.0.1]
  # The address of THIS machine's interface towards the vehicle: DDS binds and announces
  # only it (no docker/VPN/wifi side addresses in the announcements).
  interfaces: [10.77.0.2]
