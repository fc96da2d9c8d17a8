# mqa-perception-node configuration (validated at load).
dds:
  health_period_s: 1.0
perception:
  backend: ground-truth       # ground-truth: from the sim's truth topic | learned: the trained model
  model: models/perception.pt # learned: the weights (relative paths are under deploy/); not shipped yet
  max_pending_frames: 4       # observations / truths waiting for their partner (1..64)
