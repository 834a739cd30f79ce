# Short push-and-slide for the two-namespace test (tests/netns): the world of
# deploy/scenarios/push_and_slide.yaml with the board 0.1 m in front of the tool tip instead
# of 0.4 m, so contact comes ~1 s after arming and one run takes ~12 s. Scenario clock
# starts when the station arms. Pure push window: 3.5-6.5 s.
name: push_slide_netns
duration_s: 10
intents:
  # Approach: 10 cm handle offset -> ~10 cm/s; contact after ~1-1.5 s.
  - {start_s: 0.3, end_s: 3.5, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.3}
  # Push steadily along x_S.
  - {start_s: 3.5, end_s: 6.5, kind: push, axis: 0, value: 6, ramp_s: 0.3}
  # Slide up while pushing (friction 0.3 x 6 N takes 1.8 N of the 4.2 N along z).
  - {start_s: 6.5, end_s: 8, kind: push, direction: [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.3}
  # Retract, then let go of the handle.
  - {start_s: 8, end_s: 9.3, kind: hold_displacement, axis: 0, value: -0.1, ramp_s: 0.3}
  - {start_s: 9.3, end_s: 10, kind: release}
