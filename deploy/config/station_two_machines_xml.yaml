# station_two_machines.yaml with the network set up by vendor XML instead of the neutral
# dds.peers / dds.interfaces keys (deploy/dds/): for settings those keys do not cover.
#   teleop-station --config deploy/config/station_two_machines_xml.yaml [--vendor cyclonedds]
# Both vendors' files are named; only the selected vendor's is used. Paths are relative to the
# working directory (run from the repository root, as deploy/netns/two_hosts.sh does).
station:
  vehicle_id: 1                 # topics teleop/v1/{reference,feedback,vehicle_state}
  duration_s: 0                 # 0: stop when the scenario ends; SIGINT/SIGTERM stop too
  scenario: deploy/scenarios/push_and_slide.yaml
  log: ""                       # MCAP file; "" = do not record

realtime:
  rate_hz: 1000
  fifo_priority: 0              # 1..99 = SCHED_FIFO (needs CAP_SYS_NICE; warns and continues)
  lock_memory: false            # mlockall
  cpu: -1                       # pin the 1 kHz thread to this CPU; -1 = no affinity

dds:
  vendor: fastdds               # fastdds | cyclonedds (the vehicle may use the other one)
  domain_id: 0
  participant_name: station
  loopback_only: false          # real network, set up by the XML below
  fastdds_profiles_file: deploy/dds/fastdds_two_machines.xml
  fastdds_participant_profile: station
  cyclonedds_config: file://deploy/dds/cyclonedds_station_two_machines.xml
  qos:
    reference: {reliability: best_effort, history: keep_last, depth: 1, deadline_ms: 5}
    feedback: {reliability: best_effort, history: keep_last, depth: 1, deadline_ms: 5}
    state: {reliability: reliable, history: keep_last, depth: 4, heartbeat_ms: 20}

rate_control:                   # eq. (8)-(9), paper Table I
  v_max: 1.0                    # [1/s] handle offset [m] -> velocity [m/s]
  w_max: 1.0                    # [1/s]
  v_ref_limit: [1.0, 1.0, 1.0]  # [m/s] per axis
  w_ref_limit: [1.0, 1.0, 1.0]  # [rad/s] per axis
  a_ref_limit: [2.0, 2.0, 2.0]  # [m/s^2], reference velocity slew
  alpha_ref_limit: [4.0, 4.0, 4.0]

feedback:                       # eq. (10)-(12)
  K_rec: [50, 50, 50, 2, 2, 2]  # [N/m x3, N m/rad x3], paper Table I
  r_ST: [0.6, 0.0, 0.0]         # tool tip from the CoM, in S [m]
  force_limit: [30, 30, 30]     # rendered force per axis [N]
  torque_limit: [3, 3, 3]       # rendered torque per axis [N m]
  recentering: true
  interaction: true
  ramp_start_s: 0.002           # feedback older than this starts fading ...
  timeout_s: 0.1                # ... and is zero at this age (station clock)

haptic:
  backend: simulated            # the simulated operator + admittance-controlled arm
  admittance:                   # eq. (2), paper Table I; teleop-identify writes these keys
    M: [10, 10, 10, 1, 1, 1]    # [kg x3, kg m^2 x3]
    D: [5, 5, 5, 1, 1, 1]       # [N s/m x3, N m s x3]
  operator:
    model: paper_like           # paper_like (cross-axis coupling) | perfect
    seed: 1
  auto_arm: true                # the simulated operator presses "arm" when disarmed

validation:                     # received samples outside these are rejected and counted
  writer_handover_s: 0.25        # a second writer is heard only after the session writer was silent this long (> feedback.timeout_s)
  feedback: {force_abs_max_N: 200, torque_abs_max_Nm: 100}
  state: {position_abs_max_m: 1000, linear_speed_max_mps: 20, angular_speed_max_radps: 20}
