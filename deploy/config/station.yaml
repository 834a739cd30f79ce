# The operator's machine: haptic device + station service.
#   teleop-station --config deploy/config/station.yaml
# Every key is checked: an unknown key or a bad value stops the service with a message
# naming the file, the key, the value and the rule.
station:
  vehicle_id: 1                 # topics teleop/v1/{reference,feedback,vehicle_state}
  duration_s: 0                 # 0: stop when the device is finished (a simulated scenario ends); SIGINT/SIGTERM stop too
  log: ""                       # MCAP file; "" = do not record
  passivity:                    # time-domain passivity on the feedback port (delayed links)
    mode: off                   # off | observe (energies only) | control
    energy_reserve_J: 0.6

realtime:
  rate_hz: 1000
  fifo_priority: 0              # 1..99 = SCHED_FIFO (needs CAP_SYS_NICE; warns and continues)
  lock_memory: false            # mlockall
  cpu: -1                       # pin the 1 kHz thread to this CPU; -1 = no affinity

dds:
  vendor: fastdds               # fastdds | cyclonedds (the vehicle may use the other one)
  domain_id: 0
  participant_name: station
  loopback_only: true           # both services on this machine; see station_two_machines.yaml
  max_pairs: 10                 # pairs on this host and domain: 2 participant slots each + 4
                                # (docs/cost.md); the same in every service of the domain
  # QoS: the code defaults (transport::high_rate_qos / state_qos, listed in docs/config.md),
  # the same in both services so they cannot drift apart: best_effort, keep_last 1, no
  # deadline on the 1 kHz streams (the vendors restart their deadline timers on every sample,
  # Fast DDS: 25 -> 11 % of a core per service, docs/cost.md; the watchdogs do the safety);
  # reliable, keep_last 4, heartbeat 20 ms on state. Override per stream under dds.qos.<stream>.

rate_control:                   # eq. (8)-(9), paper Table I
  v_max: 1.0                    # [1/s] handle offset [m] -> velocity [m/s]
  w_max: 1.0                    # [1/s]
  v_ref_limit: [1.0, 1.0, 1.0]  # [m/s] per axis
  w_ref_limit: [1.0, 1.0, 1.0]  # [rad/s] per axis
  a_ref_limit: [2.0, 2.0, 2.0]  # [m/s^2], reference velocity slew
  alpha_ref_limit: [4.0, 4.0, 4.0]
  arm_ramp_s: 0.5               # [s] after arming, the command rises from zero over this time (docs/reliability.md)
  delay_scaling:                # slow the command at a long round trip (docs/control.md); no effect below reference_rtt_s
    enabled: true
    reference_rtt_s: 0.45       # [s] the command is scaled by reference_rtt_s / measured round trip above this
    min_scale: 0.05             # [-] floor of the scale; also the scale until a round trip is measured
    decay_s: 5.0                # [s] a shorter round trip is trusted with this time constant
    max_rtt_s: 30.0             # [s] a longer measured round trip is an outlier (rejected, counted)

feedback:                       # eq. (10)-(12); the tool (r_ST, eq. 12) is the vehicle's: its world, sent in VehicleState
  K_rec: [50, 50, 50, 2, 2, 2]  # [N/m x3, N m/rad x3], paper Table I
  force_limit: [30, 30, 30]     # rendered force per axis [N]
  torque_limit: [3, 3, 3]       # rendered torque per axis [N m]
  recentering: true
  interaction: true
  ramp_start_s: 0.002           # feedback older than this starts fading ...
                                # ... and is zero at timeout_s (station clock; the code default,
                                # the streams' one watchdog timeout, msgs/watchdog.hpp: 0.1 s)

haptic:
  backend: simulated            # simulated | spacenav | plugin (docs/devices.md); --config an overlay to switch
  admittance:                   # eq. (2), paper Table I, rendered by the device; teleop-identify writes these keys
    M: [10, 10, 10, 1, 1, 1]    # [kg x3, kg m^2 x3]
    D: [5, 5, 5, 1, 1, 1]       # [N s/m x3, N m s x3]
  simulated:                    # a scenario-driven operator holding an admittance-controlled arm
    scenario: deploy/scenarios/push_and_slide.yaml   # --scenario overrides
    operator:
      model: paper_like         # paper_like (cross-axis coupling) | perfect
      seed: 1
    auto_arm: true              # the simulated operator presses "arm" when disarmed
  spacenav:                     # 3Dconnexion SpaceMouse via spacenavd (docs/devices.md); renders no force
    full_scale: 350             # device counts at full deflection
    translation_m: 0.05         # handle offset at full deflection [m]
    rotation_rad: 0.3           # handle rotation at full deflection [rad]
    axis_map: [1, 2, 3, 4, 5, 6]  # M's x y z rx ry rz <- signed 1-based device axis
    arm_button: 0
    disarm_button: 1
    stale_timeout_s: 0.1        # deflected and silent this long -> not ok (hold)
  plugin:                       # your driver, <teleop/driver_abi.h> (docs/devices.md)
    path: /usr/lib/teleop/my_driver.so
    call_budget_us: 200         # a call longer than this is an overrun ...
    overrun_limit: 3            # ... this many in a row fault the device (hold)
    config: {}                  # passed to the driver as YAML text

decoupling:                     # aids against cross-axis coupling (all off = the paper's method)
  adaptive: {enabled: false}    # stiffen recentering on non-dominant axes while one dominates
  snap: {enabled: false, enter_ratio: 0.5, exit_ratio: 0.65}  # dominant-axis snapping
  lock: {enabled: false, initial: free}   # axis locks: free | translation_only | rotation_only | x..yaw

validation:                     # received samples outside these are rejected and counted
  writer_handover_s: 0.25        # a second writer is heard only after the session writer was silent this long (> feedback.timeout_s)
  feedback: {force_abs_max_N: 200, torque_abs_max_Nm: 100}
  state: {position_abs_max_m: 1000, linear_speed_max_mps: 20, angular_speed_max_radps: 20}

telemetry:
  record:                       # the MCAP log (docs/logging.md): chunked, indexed
    compression: zstd           # none | zstd | lz4, per chunk, on the recorder's writer thread
    chunk_size: 1048576         # [bytes] a chunk closes at this size ...
    flush_interval_ms: 50       # ... or this often: what a crash can lose
  live:                         # Foxglove WebSocket live view (docs/live.md); off by default
    enabled: false
    bind: 127.0.0.1             # this machine only; 0.0.0.0 to serve the network
    port: 8766                  # vehicle 8765, station 8766: both may run on one machine
    rate_hz: 50                 # per channel
