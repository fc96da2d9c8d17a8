# The whole mqa system on one host, every component its own process:
#   mqa launch deploy/launch/local.yaml       (Ctrl-C stops it all)
# then ask on the same domain: MQA_DOMAIN_ID=42 mqa ask "How many pens are in the bin?"
# Schema: components/launch/launch_file.h. Bare executable names are looked up next to the
# mqa binary (build/bin) first, then on PATH; relative paths in args are relative to the
# directory mqa is started from (the repository root here).
# As shipped, perception runs the learned detector and the planner the GRU, both with the
# weights of deploy/models/ (deploy/perception.yaml and deploy/planner.yaml say which; set
# `perception.backend: ground-truth` or `planner.default: graph` there for the upper bound and
# the planner that needs no weights).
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

  - name: perception
    executable: mqa-perception-node
    args: ["--config", "deploy/perception.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true

  - name: graph_store
    executable: mqa-graph-store-node
    args: ["--config", "deploy/graph_store.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true

  - name: planner
    executable: mqa-planner-node
    args: ["--config", "deploy/planner.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true

  - name: qa
    executable: mqa-qa-node
    args: ["--config", "deploy/qa.yaml"]
    restart: on-failure
    max_restarts: 3
    required: true
