# mqa-planner-node configuration (validated at load).
dds:
  health_period_s: 1.0
planner:
  default: gru              # gru (lstm, rnn, transformer): the learned planner of `model` |
                            # graph: reads the dynamic scene graph (no weights) | none: never pushes
  model: models/planner_gru.pt  # the learned planner's weights (relative paths are under deploy/)
  threads: 1                # the learned planner's torch threads (1..64)
  learned_stop: graph       # who stops the learned planner: graph (the graph planner's evidence rule
                            # on the estimated graph; README, Results) | model (its stop class, the paper's)
  learned_push: grid        # where the learned planner may push: grid (any cell and direction, the
                            # paper's decoder) | objects (the push geometry's pushes of the detected objects)
  seen_threshold: 0.5       # estimated visible fraction at which an object counts as seen
  min_explore_area_px: 400  # smaller objects are not explored as hiding places
  graph_timeout_s: 60       # wait for the scene graph of a step
  result_timeout_s: 120     # wait for the driver's answer to a push
  health_timeout_s: 3       # a required component silent this long is gone
  max_rejections: 8         # refused pushes per exploration before it stops
  queue_size: 4             # explorations waiting behind the one in hand
  required_components: [ur_driver]
