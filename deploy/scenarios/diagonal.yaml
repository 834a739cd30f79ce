# Multi-axis intents: the operator moves the handle along a diagonal and combines a
# translation with a rotation. direction is a per-axis weight (not normalised, units mix):
# the target on axis i is value * direction[i], [m] for 0..2 and [rad] for 3..5.
name: diagonal
duration_s: 30
trials: 2
rest_s: 3
intents:
  # x and y together, 3.5 cm each (~5 cm along the diagonal), then back the other way.
  - {start_s: 1, end_s: 5, kind: hold_displacement, direction: [1, 1, 0, 0, 0, 0], value: 0.035, ramp_s: 0.5}
  - {start_s: 6, end_s: 10, kind: hold_displacement, direction: [1, 1, 0, 0, 0, 0], value: -0.035, ramp_s: 0.5}
  # x with yaw: 5 cm forward while turning 0.3 rad, then the mirror.
  - {start_s: 12, end_s: 17, kind: hold_displacement, direction: [1, 0, 0, 0, 0, 6], value: 0.05, ramp_s: 0.5}
  - {start_s: 18, end_s: 23, kind: hold_displacement, direction: [1, 0, 0, 0, 0, -6], value: 0.05, ramp_s: 0.5}
  # z with pitch, pushed rather than held (feed-forward 2 N up and 0.4 N m pitch).
  - {start_s: 24, end_s: 28, kind: push, direction: [0, 0, 1, 0, 0.2, 0], value: 2, ramp_s: 0.5}
