# Stability suite scenario: push-and-slide against a stiff wall (10 kN/m: a rigid board with
# a short stiff tool). The tool tip starts 2 mm in front of the wall, so the force response is
# the teleoperation loop's and not an impact (at the 0.2 m/s this push commands, a 4.5 kg
# impedance hitting 10 kN/m spikes to ~40 N whatever the link does). The operator pushes the
# handle with a steady 10 N feed-forward along x_S (rate control: once settled, the contact
# force equals the push), then keeps pushing while adding 5 N upward to slide.
# Axes of M = S: [x y z roll pitch yaw].
name: stability_push_slide_stiff_wall
duration_s: 20
intents:
  - {start_s: 1, end_s: 15, kind: push, axis: 0, value: 10, ramp_s: 0.5}
  - {start_s: 15, end_s: 20, kind: push, direction: [1, 0, 0.5, 0, 0, 0], value: 10, ramp_s: 0.3}
