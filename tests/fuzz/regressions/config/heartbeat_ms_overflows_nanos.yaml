dds:
  vendor: fastdds
  domain_id: 0
  qos:
    state: {heartbeat_ms: 1e300}
