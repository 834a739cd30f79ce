# Identification excitation for the operator + haptic device model (eq. 1, 2): a multisine
# wrench on all six handle axes for 60 s. Each axis gets its own interleaved set of
# frequencies (no two axes share one) so their responses separate in the spectrum; the band
# 0.1-4 Hz covers the arm/admittance dynamics (poles around 0.5-3 Hz with K_rec). Amplitudes
# bound each axis' peak: [N] for 0..2, [N m] for 3..5 (Schroeder phases, low crest factor).
name: identification
duration_s: 62
intents:
  - kind: multisine
    signal: force
    start_s: 1
    end_s: 61
    ramp_s: 2
    amplitudes: [4.0, 4.0, 4.0, 0.4, 0.4, 0.4]
    frequencies_hz:
      - [0.10, 0.35, 0.80, 1.45, 2.30, 3.40]
      - [0.15, 0.40, 0.90, 1.60, 2.50, 3.60]
      - [0.20, 0.50, 1.00, 1.75, 2.70, 3.80]
      - [0.25, 0.55, 1.10, 1.90, 2.90, 4.00]
      - [0.30, 0.65, 1.20, 2.05, 3.05, 3.70]
      - [0.05, 0.70, 1.30, 2.15, 3.20, 3.90]
