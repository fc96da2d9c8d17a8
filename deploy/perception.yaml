# mqa-perception-node configuration (validated at load).
dds:
  health_period_s: 1.0
perception:
  backend: learned            # learned: the trained RGB-D segmenter (model below) | ground-truth: from the sim's truth topic (ablations, upper bounds)
  model: models/perception.pt # learned: the weights (relative paths are under deploy/)
  threads: 1                  # learned: torch threads (1..64)
  symmetries: 0               # learned: test-time views of each frame averaged, 1, 2, 4 or 8 (0: the count the model was tuned with; README, Perception)
  max_pending_frames: 4       # observations / truths waiting for their partner (1..64)
