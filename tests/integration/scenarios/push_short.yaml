# CI variant of deploy/scenarios/push_and_slide.yaml: the same world (board 0.4 m in front of
# the tool tip, same wall and tool), the approach sped up (10 cm handle offset -> ~9 cm/s,
# contact after ~5 s) and one long pure push so that it settles: with the paper's handle
# (M_adm 10 kg, D_adm 5 N s/m, K_rec 50 N/m: damping ratio ~0.1) the felt force rings for a
# few seconds after the push starts. Steady pure-push window: 13-16.8 s (scenario clock).
# One slide up, then retract. A run is ~22 s instead of ~50 s.
name: push_short
duration_s: 21
intents:
  - {start_s: 0.5, end_s: 6, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
  - {start_s: 6, end_s: 17, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  - {start_s: 17, end_s: 19, kind: push, direction: [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 19, end_s: 21, kind: hold_displacement, axis: 0, value: -0.1, ramp_s: 0.5}
