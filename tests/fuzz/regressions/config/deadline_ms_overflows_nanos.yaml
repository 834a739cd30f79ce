dds:
  vendor: fastdds
  domain_id: 0
  qos:
    reference: {deadline_ms: 1e300}
