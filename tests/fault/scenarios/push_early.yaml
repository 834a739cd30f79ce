# Fault-suite scenario: the push_short world with the board 0.12 m (instead of 0.25 m) in
# front of the tool tip, so one short run has free flight (the handle held 10 cm forward:
# ~9 cm/s towards the board, for link faults while moving) and, from ~3 s after arming,
# a steady 6 N push on the board (for faults while the interaction feedback is non-zero).
name: push_early
duration_s: 40
intents:
  - {start_s: 0.5, end_s: 3.5, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
  - {start_s: 3.5, end_s: 40, kind: push, axis: 0, value: 6, ramp_s: 0.5}
