# The robot cell alone (simulation + UR driver): `mqa launch deploy/launch/demo.yaml`
# (Ctrl-C stops it). The whole system (with perception, graph store, planner and QA service)
# is deploy/launch/local.yaml; this file is the "machine A" half of a two-machine setup.
# Schema: components/launch/launch_file.h. Bare executable names are looked up next to the
# mqa binary (build/bin) first, then on PATH; relative paths in args are relative to the
# directory mqa is started from (the repository root here).
domain_id: 42            # every child gets MQA_DOMAIN_ID=42
shutdown_grace_s: 5.0    # SIGTERM, then SIGKILL after this long
restart_backoff_s: 0.5   # first restart delay, doubled per restart (at most 5 s)
components:
  - name: sim
    executable: mqa-sim-node
    args: ["--config", "deploy/sim.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true

  - name: ur_driver
    executable: mqa-ur-driver-node
    args: ["--config", "deploy/ur_driver.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true
    start_delay_s: 0.5   # after the simulation is up
