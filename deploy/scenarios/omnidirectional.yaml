# The paper's omnidirectional test (Fig. 4): the operator displaces the handle along each of
# the six axes in turn, first positive then negative, and holds it; five trials with a rest
# in between. Axes are those of the handle idle frame M (aligned with S): 0..2 translation
# [m], 3..5 rotation [rad]. With v_max = w_max = 1 /s a 5 cm / 0.35 rad hold commands about
# 5 cm/s / 0.3 rad/s. Cross-axis motion during each hold is the coupling the paper reports.
name: omnidirectional
duration_s: 48
trials: 5
rest_s: 2
intents:
  # x: +0.05 m, then -0.05 m
  - {start_s: 0.5, end_s: 3.5, kind: hold_displacement, axis: 0, value: 0.05, ramp_s: 0.4}
  - {start_s: 4.5, end_s: 7.5, kind: hold_displacement, axis: 0, value: -0.05, ramp_s: 0.4}
  # y: +0.05 m, then -0.05 m
  - {start_s: 8.5, end_s: 11.5, kind: hold_displacement, axis: 1, value: 0.05, ramp_s: 0.4}
  - {start_s: 12.5, end_s: 15.5, kind: hold_displacement, axis: 1, value: -0.05, ramp_s: 0.4}
  # z: +0.05 m, then -0.05 m
  - {start_s: 16.5, end_s: 19.5, kind: hold_displacement, axis: 2, value: 0.05, ramp_s: 0.4}
  - {start_s: 20.5, end_s: 23.5, kind: hold_displacement, axis: 2, value: -0.05, ramp_s: 0.4}
  # roll: +0.35 rad, then -0.35 rad
  - {start_s: 24.5, end_s: 27.5, kind: hold_displacement, axis: 3, value: 0.35, ramp_s: 0.4}
  - {start_s: 28.5, end_s: 31.5, kind: hold_displacement, axis: 3, value: -0.35, ramp_s: 0.4}
  # pitch: +0.35 rad, then -0.35 rad
  - {start_s: 32.5, end_s: 35.5, kind: hold_displacement, axis: 4, value: 0.35, ramp_s: 0.4}
  - {start_s: 36.5, end_s: 39.5, kind: hold_displacement, axis: 4, value: -0.35, ramp_s: 0.4}
  # yaw: +0.35 rad, then -0.35 rad
  - {start_s: 40.5, end_s: 43.5, kind: hold_displacement, axis: 5, value: 0.35, ramp_s: 0.4}
  - {start_s: 44.5, end_s: 47.5, kind: hold_displacement, axis: 5, value: -0.35, ramp_s: 0.4}
