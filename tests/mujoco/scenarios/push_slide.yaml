# Push-and-slide on the MuJoCo vehicle (deploy/config/vehicle_mujoco.yaml, whiteboard 0.4 m
# ahead of the tip): approach (10 cm handle offset, contact after ~5 s), push 6 N, slide up,
# slide down, retract. Windows (scenario clock): push 9-11.8 s, up 12.5-15.5 s, down 17.5-19.5 s.
name: push_slide_mujoco
duration_s: 22
intents:
  - {start_s: 0.5, end_s: 6, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
  - {start_s: 6, end_s: 12, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  - {start_s: 12, end_s: 16, kind: push, direction: [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 16, end_s: 20, kind: push, direction: [1, 0, -0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 20, end_s: 22, kind: hold_displacement, axis: 0, value: -0.1, ramp_s: 0.5}
