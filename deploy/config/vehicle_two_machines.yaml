# The aerial robot's companion computer (vehicle service) when the station is another machine.
#   teleop-vehicle --config deploy/config/vehicle_two_machines.yaml [--vendor cyclonedds]
# Same as vehicle.yaml except the dds section: the vehicle at 10.77.0.1, the station at
# 10.77.0.2 (the addresses deploy/netns/two_hosts.sh gives its two network namespaces). On
# real machines, put their addresses in dds.peers / dds.interfaces; nothing else changes.
vehicle:
  vehicle_id: 1
  duration_s: 0                 # 0: run until SIGINT/SIGTERM
  scenario: deploy/scenarios/push_and_slide.yaml   # the world: wall and initial pose
  log: ""
  state_rate_hz: 50             # VehicleState rate (Feedback goes at the loop rate)
  reference_timeout_s: 0.1      # hold when the last valid reference is older (vehicle clock)
  extrapolate_reference: true   # move the last reference with its twist between samples
  impedance:                    # eq. (3), rendered; teleop-identify writes these keys
    M: [4.5, 4.5, 4.5, 0.3, 0.3, 0.3]            # [kg x3, kg m^2 x3]
    D: [26.833, 26.833, 26.833, 2.1909, 2.1909, 2.1909]  # [N s/m, N m s], damping ratio 1
    K: [40, 40, 40, 4, 4, 4]                     # [N/m x3, N m/rad x3]
  control:
    force_limit: [80, 80, 80]   # control wrench saturation per axis of S [N]
    torque_limit: [8, 8, 8]     # [N m]
    external_wrench_feedforward: true
  plant:
    model: ideal_impedance      # ideal_impedance | rigid_body (saturation degrades tracking)
    mass_kg: 4.5
    inertia: [0.3, 0.3, 0.3]    # [kg m^2]
    wrench_max: [30, 30, 30, 5, 5, 5]
  ft_sensor: {noise_force_N: 0.05, noise_torque_Nm: 0.005, seed: 2}

realtime:
  rate_hz: 1000
  fifo_priority: 0
  lock_memory: false
  cpu: -1

dds:
  vendor: fastdds
  domain_id: 0
  participant_name: vehicle
  loopback_only: false          # real network: the addresses below
  # Unicast discovery: the station's address. Multicast discovery (peers: []) also works on a
  # LAN whose switch forwards multicast; unicast peers also work across routed networks.
  peers: [10.77.0.2]
  # The address of THIS machine's interface towards the station: DDS binds and announces
  # only it (no docker/VPN/wifi side addresses in the announcements).
  interfaces: [10.77.0.1]
  qos:
    reference: {reliability: best_effort, history: keep_last, depth: 1, deadline_ms: 5}
    feedback: {reliability: best_effort, history: keep_last, depth: 1, deadline_ms: 5}
    state: {reliability: reliable, history: keep_last, depth: 4, heartbeat_ms: 20}

validation:                     # received samples outside these are rejected and counted
  writer_handover_s: 0.25        # a second writer is heard only after the session writer was silent this long (> reference_timeout_s)
  reference: {position_abs_max_m: 1000, linear_speed_max_mps: 2, angular_speed_max_radps: 2}
