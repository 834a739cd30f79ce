# Overlay: the station on a SpaceMouse (docs/devices.md), for the end-to-end test.
haptic:
  backend: spacenav
  spacenav:
    translation_m: 0.05        # full deflection -> 0.05 m handle offset -> 0.05 m/s (v_max 1 /s)
