# Arming-suite scenario: the operator deflects the handle 5 cm forward the moment the station
# arms (no ramp) and holds it there, so the deflection is already there while the station
# waits for the vehicle to track: the command must still start from rest.
name: deflect_at_arming
duration_s: 30
intents:
  - {start_s: 0.0, end_s: 30, kind: hold_displacement, axis: 0, value: 0.05, ramp_s: 0.0}
