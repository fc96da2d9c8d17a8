# mqa-graph-store-node configuration (validated at load).
dds:
  health_period_s: 1.0
graph_store:
  # The SQLite database is <data_dir>/<database_file>; data_dir is created when
  # absent (relative paths are from the working directory).
  data_dir: /tmp/mqa/graph_store
  database_file: graph.sqlite
  fsync_each_step: false      # true: synchronous=FULL (survives power loss, slower)
  frame_cache: 8              # observations / unjoined detections kept, by (episode, step)
  episode_cache: 4            # episodes' dynamic graphs kept in memory
  relations: learned          # learned: a forest over the pairs' evidence (ours, trained) | mask: touching
                              # masks + depth step (ours) | paper: the paper's box rule
  relation_model: models/relations.forest  # relations: learned: the forest (relative to deploy/, or absolute)
  relation_threshold: 0.25    # relations: learned: stacked when the forest's score reaches this (< 0: the
                              # model's, 0.36); 0.25 was chosen on the QA validation splits with the
                              # learned detector (models/relations.md, "Closed loop")
  alignment: tracked          # tracked: Hungarian over all nodes | paper: key-node shift
  seen_threshold: 0.5         # visible fraction that counts an object as seen
  push_length_px: 56
  push_half_width_px: 12
  max_match_distance_px: 48
  unassigned_cost: 2.0
  category_switch_min_iou: 0.5  # a detection may continue a node of another category where the boxes
                                # overlap this much (a flipped category; > 1: never; README, scene graph)
  category_switch_cost: 1.0     # added to the pair's cost when the categories differ
  mask_touch_radius_px: 2
  mask_depth_step_m: 0.003     # depth step across the contact that means stacked (the evaluations' value)
  mask_step_radius_px: 5      # pixel pairs this far apart sample the depth step (>= touch radius)
  mask_through_stack_overlap_px: 0  # > 0: A on C on B is A over B when their boxes overlap by this (px)
  drop_refuted: true          # drop a node detected at one step only that a later frame refutes: not
                              # detected where its place shows the same surface (README, scene graph)
  refute_depth_m: 0.005       # "the same surface": median depth over its last mask within this (m)
  reveal_min_px: 16           # a push moved B away: A, which stayed put, showing on this many of B's last
                              # pixels (no nearer than B was) lay under B (0: off; README, scene graph)
