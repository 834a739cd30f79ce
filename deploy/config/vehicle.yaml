# The aerial robot's companion computer: vehicle service.
#   teleop-vehicle --config deploy/config/vehicle.yaml
vehicle:
  vehicle_id: 1
  duration_s: 0                 # 0: run until SIGINT/SIGTERM
  log: ""
  state_rate_hz: 50             # VehicleState rate (Feedback goes at the loop rate)
  # reference_timeout_s: hold when the last valid reference is older (vehicle clock); the code
  # default, the streams' one watchdog timeout (msgs/watchdog.hpp: 0.1 s)
  extrapolate_reference: true   # move the last reference with its twist between samples
  passivity:                    # time-domain passivity on the reference port (delayed links)
    mode: off                   # off | observe (energies only) | control
    energy_reserve_J: 0.6
    drift_return_rate: 0.5      # [1/s] drift returned out of contact
    drift_return_speed_max: 0.05
    drift_return_max_wrench: 1.0
  impedance:                    # eq. (3), rendered; teleop-identify writes these keys
    M: [4.5, 4.5, 4.5, 0.3, 0.3, 0.3]            # [kg x3, kg m^2 x3]
    D: [26.833, 26.833, 26.833, 6.9282, 6.9282, 6.9282]  # [N s/m, N m s], damping ratio 1: 2 sqrt(K M)
    # Soft in translation (contact forces of the paper for decimetres of reference penetration),
    # stiff in rotation so the friction torque of push-and-slide (~2 N m at the 0.6 m rod)
    # pitches the vehicle by about 3 degrees, as in the paper's Fig. 6 (docs/control.md).
    K: [40, 40, 40, 40, 40, 40]                  # [N/m x3, N m/rad x3]
  model:                        # the controller's plant model (compensation terms)
    mass_kg: 4.5
    inertia: [0.3, 0.3, 0.3]    # [kg m^2]
  control:
    force_limit: [80, 80, 80]   # control wrench saturation per axis of S [N]
    torque_limit: [8, 8, 8]     # [N m]
    external_wrench_feedforward: true

platform:
  backend: simulated            # simulated | mujoco (overlay vehicle_mujoco.yaml) | plugin (a flight-controller bridge, docs/devices.md)
  simulated:                    # an OMAV plant in a world, with an F/T sensor at the rod mount
    world: deploy/worlds/whiteboard.yaml   # wall, tool, start pose (--world overrides)
    plant:
      model: ideal_impedance    # ideal_impedance | rigid_body (saturation degrades tracking)
      wrench_max: [30, 30, 30, 5, 5, 5]    # rigid body: [N x3, N m x3] beyond gravity
    ft_sensor: {noise_force_N: 0.05, noise_torque_Nm: 0.005, seed: 2}
    contact_threshold_N: 1.0    # |f| at the CoM above which contact is reported
  plugin:                       # your flight-controller bridge, <teleop/driver_abi.h> (docs/devices.md)
    path: /usr/lib/teleop/my_bridge.so
    call_budget_us: 200
    overrun_limit: 3
    config: {}                  # passed to the bridge as YAML text

realtime:
  rate_hz: 1000
  fifo_priority: 0
  lock_memory: false
  cpu: -1

dds:
  vendor: fastdds
  domain_id: 0
  participant_name: vehicle
  loopback_only: true
  max_pairs: 10                 # pairs on this host and domain: 2 participant slots each + 4
                                # (docs/cost.md); the same in every service of the domain
  # QoS: the code defaults (transport::high_rate_qos / state_qos, listed in docs/config.md),
  # the same in both services so they cannot drift apart: best_effort, keep_last 1, no
  # deadline on the 1 kHz streams (the vendors restart their deadline timers on every sample,
  # Fast DDS: 25 -> 11 % of a core per service, docs/cost.md; the watchdogs do the safety);
  # reliable, keep_last 4, heartbeat 20 ms on state. Override per stream under dds.qos.<stream>.

validation:                     # received samples outside these are rejected and counted
  writer_handover_s: 0.25        # a second writer is heard only after the session writer was silent this long (> reference_timeout_s)
  reference: {position_abs_max_m: 1000, linear_speed_max_mps: 2, angular_speed_max_radps: 2}

telemetry:
  record:                       # the MCAP log (docs/logging.md): chunked, indexed
    compression: zstd           # none | zstd | lz4, per chunk, on the recorder's writer thread
    chunk_size: 1048576         # [bytes] a chunk closes at this size ...
    flush_interval_ms: 50       # ... or this often: what a crash can lose
  live:                         # Foxglove WebSocket live view (docs/live.md); off by default
    enabled: false
    bind: 127.0.0.1             # this machine only; 0.0.0.0 to serve the network
    port: 8765                  # vehicle 8765, station 8766: both may run on one machine
    rate_hz: 50                 # per channel
