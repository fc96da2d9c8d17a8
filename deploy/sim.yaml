# mqa-sim-node configuration (validated at load: an unknown or bad key is an error).
dds:
  # domain_id: 0            # default: MQA_DOMAIN_ID, else 0
  # transport: shm+udp      # shm+udp | udp | shm
  # discovery_server: ""    # "IP:PORT" of `fastdds discovery`, else multicast
  health_period_s: 1.0
sim:
  # catalogue: deploy/catalogue.yaml   # default: the shipped catalogue
  rgb_noise_stddev: 2.0     # 8-bit levels, seeded
  depth_noise_m: 0.0015     # Kinect-like, stddev = this * z^2
  noise_seed: 0
  publish_instances: true   # ground-truth instance ids (training / evaluation only)
  initial_reset: {seed: 1, difficulty: easy}
