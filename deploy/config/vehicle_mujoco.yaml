# Overlay: the vehicle simulated in MuJoCo, the tiltrotor OMAV with allocation, rotor lag,
# tilt servos, a pose estimate and the soft-tipped rod (docs/mujoco.md).
#   teleop-vehicle --config deploy/config/vehicle.yaml --config deploy/config/vehicle_mujoco.yaml
# Stand-ins for what is not published are marked; each realism part is a switch.
vehicle:
  model:
    inertia: [0.0908, 0.1236, 0.2057]   # [kg m^2] composite at the CoM of omav.xml (rod included)
platform:
  backend: mujoco
  mujoco:
    vehicle_model: deploy/mujoco/omav.xml    # the OMAV and its rod (names the backend needs listed there)
    structure: deploy/mujoco/whiteboard.xml  # | identification_board.xml | free_flight.xml | pipe.xml | yours
    start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}   # [m], [w, x, y, z]
    tip: {stiffness_N_per_m: 2000, damping_Ns_per_m: 30}   # the soft ball: the contact's k and c
    motor: {lag: true, time_constant_s: 0.0125, thrust_max_N: 20.8}   # per rotor; stand-ins (RotorS)
    servo: {slew_limit: true, slew_rate_radps: 6, torque_max_Nm: 1.4}  # stand-ins (XL430 class)
    estimator:                  # false: the core sees the simulator's true state
      enabled: true
      pose_rate_hz: 100         # motion capture
      pose_latency_s: 0.005
      pose_noise_m: 0.0005
      pose_noise_rad: 0.002
      gyro_noise_radps: 0.003
      accel_noise_mps2: 0.03
    ft_sensor: {noise_force_N: 0.05, noise_torque_Nm: 0.005}
    seed: 2
    contact_threshold_N: 1.0
