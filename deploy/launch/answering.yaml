# The answering half of a two-machine setup: perception, graph store, planner and QA service,
# for a host that sees the robot cell (deploy/launch/demo.yaml: sim + driver) on the same
# domain: `mqa launch deploy/launch/answering.yaml`. Schema: components/launch/launch_file.h.
domain_id: 42
shutdown_grace_s: 5.0
restart_backoff_s: 0.5
components:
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
