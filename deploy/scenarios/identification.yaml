# Identification excitation for both sides (teleop-identify), 60 s of multisine.
#
# Haptic side, eq. (1), (2): the operator tracks a multisine handle displacement on all six
# axes (the human PD of the simulated operator; the logged human wrench is what excites
# eq. 2). Each axis gets its own interleaved set of frequencies (no two axes share one); the
# band 0.05-4 Hz covers the arm/admittance dynamics. Amplitudes bound each axis' peak: [m]
# for 0..2, [rad] for 3..5 (Schroeder phases). A displacement, not a force: the felt contact
# force would push a force-driven handle back out of the wall (measured: contact on 5 % of
# the samples, friction below the F/T noise); the operator's PD holds the profile.
#
# Vehicle side, eq. (3): M_v a + D_v e_v + K_v e_p = tau_ext. Under rate control the handle
# motion makes the reference accelerate; that excites the error dynamics on every axis, but
# only through -M_v a_ref, i.e. it fixes D_v/M_v and K_v/M_v and not the scale. The scale needs
# a measured external wrench on every axis, hence the wall, 5 mm in front of the tool tip.
# Under rate control the reference is the integral of the handle displacement; with these
# Schroeder phases the x profile integrates to ~0.028 m - 0.026 m cos(2 pi 0.1 t): the tip is
# pressed against the wall most of the time with up to ~2 N, while the y/z/rotation profiles
# slide it along the wall (friction). The rod is bent
# 0.12 m below the body x axis at the tip (r_ST_S), so the normal force also pitches and the
# sideways friction also rolls the vehicle: with a straight rod along x_S the tip force never
# has a moment about x_S and M_v, D_v, K_v of roll could not be identified.
name: identification
duration_s: 62
intents:
  - kind: multisine
    signal: displacement
    start_s: 1
    end_s: 61
    ramp_s: 2
    amplitudes: [0.10, 0.06, 0.06, 0.15, 0.15, 0.15]
    frequencies_hz:
      - [0.10, 0.35, 0.80, 1.45, 2.30, 3.40]
      - [0.15, 0.40, 0.90, 1.60, 2.50, 3.60]
      - [0.20, 0.50, 1.00, 1.75, 2.70, 3.80]
      - [0.25, 0.55, 1.10, 1.90, 2.90, 4.00]
      - [0.30, 0.65, 1.20, 2.05, 3.05, 3.70]
      - [0.05, 0.70, 1.30, 2.15, 3.20, 3.90]
