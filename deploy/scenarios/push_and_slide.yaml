# The paper's push-and-slide experiment (Fig. 5, 6): approach a whiteboard along its normal
# (x_S), push against it with a steady force, slide up (+z_W) and down (-z_W) while keeping
# the push, then retract. The vehicle starts with S aligned with W, the tool tip 0.4 m in
# front of the board. Pushes are the operator's feed-forward wrench on the handle [N]; under
# rate control the handle settles where recentering plus felt contact force balance it.
name: push_and_slide
duration_s: 48
intents:
  # Approach: 5 cm handle displacement -> ~4 cm/s; contact after ~10 s.
  - {start_s: 1, end_s: 13, kind: hold_displacement, axis: 0, value: 0.05, ramp_s: 0.5}
  # Push steadily along x_S.
  - {start_s: 13, end_s: 18, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  # Slide up: keep pushing x, add 4.2 N along z; friction (0.3 x 6 N) takes 1.8 N of it.
  - {start_s: 18, end_s: 24, kind: push, direction: [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 24, end_s: 26, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  # Slide down.
  - {start_s: 26, end_s: 32, kind: push, direction: [1, 0, -0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 32, end_s: 34, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  # Retract, then let go of the handle.
  - {start_s: 34, end_s: 42, kind: hold_displacement, axis: 0, value: -0.05, ramp_s: 0.5}
  - {start_s: 42, end_s: 48, kind: release}
