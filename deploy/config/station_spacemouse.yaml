# Overlay: drive the station with a 3Dconnexion SpaceMouse (spacenavd running; docs/devices.md).
#   teleop-station --config deploy/config/station.yaml --config deploy/config/station_spacemouse.yaml
# The scale and buttons are under haptic.spacenav in station.yaml; the station runs unilaterally
# (a SpaceMouse renders no force) and says so at start.
haptic:
  backend: spacenav
